#include "actor/eval/study.h"

#include <cmath>

#include <gtest/gtest.h>

namespace cfsnav::actor::eval {
namespace {

Study TwoMethods() {
  Study s;
  s.set_name("t");
  for (const char* label : {"CFS", "SAC+RAE"}) {
    StudyMethod* m = s.add_method();
    m->set_label(label);
    m->set_config("configs/quickstart.pbtxt");
  }
  for (uint64_t seed : {1, 2, 3}) s.add_seeds(seed);
  s.set_max_updates(100);
  return s;
}

EvalSuite OneScenario() {
  EvalSuite suite;
  auto* column = suite.add_table()->add_column();
  column->set_label("Playground");
  column->set_scenario("playground");
  return suite;
}

StudyRunResult Result(const std::string& method, uint64_t seed, double success) {
  StudyRunResult r;
  r.set_method(method);
  r.set_seed(seed);
  StudyScenarioResult* s = r.add_scenario();
  s->set_scenario("playground");
  s->set_success(success);
  s->set_spl(success / 2);
  s->set_extra_distance(1);
  s->set_speed(1);
  return r;
}

TEST(StudyTest, TheShippedSmokeStudyLoads) {
  const auto study = LoadStudy("configs/study/smoke.pbtxt");
  ASSERT_TRUE(study.ok()) << study.status().message();
  EXPECT_EQ(study->method_size(), 2);
  EXPECT_EQ(LayoutOf(*study).RunDir("CFS", 2), "runs/study/smoke/runs/CFS/seed2");
  EXPECT_EQ(LayoutOf(*study).ResultFile("CFS", 2), "runs/study/smoke/eval/CFS/seed2.pbtxt");
}

TEST(StudyTest, TheDifferenceIsPairedBySeedAndLeavesOutSeedsOneMethodLacks) {
  // Seeds differ a lot, CFS is 20 points ahead on each: paired, the interval is [20, 20].
  const std::vector<StudyRunResult> results = {Result("CFS", 1, 0.9),     Result("CFS", 2, 0.5),
                                               Result("CFS", 3, 0.7),     Result("SAC+RAE", 1, 0.7),
                                               Result("SAC+RAE", 2, 0.3), Result("other", 1, 0.0)};
  const auto aggregates = Aggregate(TwoMethods(), OneScenario(), results);
  ASSERT_EQ(aggregates.size(), 1u);
  ASSERT_EQ(aggregates[0].methods.size(), 2u);
  const MethodAggregate& cfs = aggregates[0].methods[0];
  EXPECT_EQ(cfs.seeds, 3);
  EXPECT_NEAR(cfs.success.mean, 70, 1e-9);
  EXPECT_GT(cfs.success.high - cfs.success.low, 40);  // the seeds' spread
  ASSERT_TRUE(cfs.compared);
  EXPECT_EQ(cfs.success_difference.n, 2);  // seed 3 has no baseline
  EXPECT_NEAR(cfs.success_difference.mean, 20, 1e-9);
  EXPECT_NEAR(cfs.success_difference.low, 20, 1e-9);
  EXPECT_NEAR(cfs.success_difference.high, 20, 1e-9);
  EXPECT_NEAR(cfs.spl_difference.mean, 10, 1e-9);
  const MethodAggregate& baseline = aggregates[0].methods[1];
  EXPECT_FALSE(baseline.compared);
  EXPECT_EQ(baseline.seeds, 2);
}

TEST(StudyTest, TheBootstrapIntervalHoldsTheMeanAndIsReproducible) {
  const std::vector<double> samples = {1, 4, 2, 8, 5, 7};
  const plot::MeanInterval a = BootstrapMean(samples, 2000), b = BootstrapMean(samples, 2000);
  EXPECT_NEAR(a.mean, 4.5, 1e-12);
  EXPECT_LT(a.low, a.mean);
  EXPECT_GT(a.high, a.mean);
  EXPECT_GE(a.low, 1);
  EXPECT_LE(a.high, 8);
  EXPECT_EQ(a.low, b.low);
  EXPECT_EQ(a.high, b.high);
  EXPECT_EQ(BootstrapMean({}, 100).n, 0);
  EXPECT_TRUE(std::isnan(BootstrapMean({}, 100).mean));
}

TEST(StudyTest, QualityIsTheFirstValidationAtTheTargetAndTheWorstUpToThreeTimesIt) {
  const std::vector<std::pair<int64_t, double>> v = {{1000, 0.5},  {2000, 0.925}, {3000, 0.85},
                                                     {4000, 0.95}, {6000, 0.875}, {7000, 0.1}};
  const RunQuality q = Quality(v, 0.9, [](int64_t u) { return u / 10.0; });
  ASSERT_TRUE(q.reached);
  EXPECT_EQ(q.updates, 2000);
  EXPECT_EQ(q.seconds, 200);
  EXPECT_EQ(q.worst_after, 0.85);  // 7000 is past 3 x 2000
  EXPECT_EQ(q.validated_to, 6000);
  EXPECT_FALSE(Quality({{1000, 0.5}}, 0.9, [](int64_t) { return 0.0; }).reached);
}

TEST(StudyTest, TheMedianLeavesOutNonFiniteValues) {
  EXPECT_EQ(Median({3, 1, 2}), 2);
  EXPECT_EQ(Median({4, 1, 2, 3}), 2.5);
  EXPECT_EQ(Median({1, std::nan(""), 5}), 3);
  EXPECT_TRUE(std::isnan(Median({})));
}

TEST(StudyTest, TheIdentityIsTheNameMethodsAndOverridesOnly) {
  Study a = TwoMethods(), b = TwoMethods();
  b.add_seeds(4);
  b.set_max_updates(500);
  EXPECT_EQ(StudyIdentity(a), StudyIdentity(b));
  b.mutable_method(0)->add_set("sac.batch_size=32");
  EXPECT_NE(StudyIdentity(a), StudyIdentity(b));
}

}  // namespace
}  // namespace cfsnav::actor::eval
