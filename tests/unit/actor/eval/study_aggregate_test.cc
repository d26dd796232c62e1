#include "actor/eval/study_aggregate.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/support/study_results.h"

namespace cfsnav::actor::eval {
namespace {

using cfsnav::testing::Result;
using cfsnav::testing::Scenarios;
using cfsnav::testing::TwoMethods;

// CFS and SAC+RAE over `seeds`, their playground success in points.
std::vector<StudyRunResult> Playground(const std::vector<double>& cfs, const std::vector<double>& sac) {
  std::vector<StudyRunResult> results;
  for (std::size_t k = 0; k < cfs.size(); ++k) results.push_back(Result("CFS", k + 1, {{"playground", cfs[k] / 100}}));
  for (std::size_t k = 0; k < sac.size(); ++k)
    results.push_back(Result("SAC+RAE", k + 1, {{"playground", sac[k] / 100}}));
  return results;
}

TEST(StudyAggregateTest, TwoSeedsGiveNoVerdict) {
  // CFS 20 points ahead on both seeds: the old bootstrap called it "ahead beyond the CI".
  const auto a = Aggregate(TwoMethods({1, 2}), Scenarios({"playground"}), Playground({90, 50}, {70, 30}));
  ASSERT_TRUE(a.ok()) << a.status().message();
  const MethodAggregate& cfs = a->scenarios[0].methods[0];
  ASSERT_TRUE(cfs.compared);
  EXPECT_EQ(cfs.success_difference.verdict, Verdict::kTooFewSeeds);
  EXPECT_TRUE(std::isnan(cfs.success_difference.test.p));
  EXPECT_NEAR(cfs.success_difference.difference.mean, 20, 1e-9);
  EXPECT_EQ(TextOf(cfs.success_difference.verdict), "too few seeds");
  EXPECT_FALSE(a->scenarios[0].methods[1].compared);
}

TEST(StudyAggregateTest, SuccessIntervalsStayInsideZeroToHundred) {
  const auto a = Aggregate(TwoMethods({1, 2}), Scenarios({"playground"}), Playground({100, 50}, {0, 100}));
  ASSERT_TRUE(a.ok());
  for (const MethodAggregate& m : a->scenarios[0].methods) {
    EXPECT_GE(m.success.low, 0) << m.method;
    EXPECT_LE(m.success.high, 100) << m.method;
    EXPECT_EQ(stats::NameOf(m.success.method), "logit-t");
    EXPECT_EQ(stats::NameOf(m.extra_distance.method), "t");
  }
}

TEST(StudyAggregateTest, FiveSeparatedSeedsAreAheadByTheTwoSampleTest) {
  // Anti-correlated pairs: pairing doubles the variance of the differences, so AUTO drops it;
  // the two-sample test's p is 2 / C(10, 5).
  const auto a = Aggregate(TwoMethods({1, 2, 3, 4, 5}), Scenarios({"playground"}),
                           Playground({90, 91, 92, 93, 94}, {84, 83, 82, 81, 80}));
  ASSERT_TRUE(a.ok());
  ASSERT_EQ(a->pairing.size(), 1u);
  EXPECT_FALSE(a->pairing[0].paired);
  EXPECT_NEAR(a->pairing[0].variance_ratio, 2, 1e-9);  // Var(d) 10 against 2.5 + 2.5
  const Comparison& c = a->scenarios[0].methods[0].success_difference;
  EXPECT_FALSE(c.paired);
  EXPECT_EQ(stats::NameOf(c.difference.method), "welch-t");
  EXPECT_DOUBLE_EQ(c.test.p, 2.0 / 252);
  EXPECT_DOUBLE_EQ(c.p_adjusted, 2.0 / 252);  // a family of one scenario
  EXPECT_EQ(c.verdict, Verdict::kAhead);
  EXPECT_NEAR(c.correlation, -1, 1e-12);
}

TEST(StudyAggregateTest, CorrelatedSeedsArePairedFromSixPairsOn) {
  // CFS 2 points above SAC+RAE on every seed, the seeds 10 points apart: pairing removes the
  // seeds' spread. Six pairs: the sign-flip test's p is 2/64, below 0.05.
  const auto a = Aggregate(TwoMethods({1, 2, 3, 4, 5, 6}), Scenarios({"playground"}),
                           Playground({42, 52, 62.5, 71.5, 82, 92}, {40, 50, 60, 70, 80, 90}));
  ASSERT_TRUE(a.ok());
  EXPECT_TRUE(a->pairing[0].paired);
  EXPECT_EQ(a->pairing[0].pairs, 6);
  EXPECT_LT(a->pairing[0].variance_ratio, 0.01);
  // (t(10) / t(5))^2 = (2.228139 / 2.570582)^2.
  EXPECT_NEAR(a->pairing[0].break_even_ratio, 0.751311, 1e-5);
  const Comparison& c = a->scenarios[0].methods[0].success_difference;
  EXPECT_TRUE(c.paired);
  EXPECT_EQ(stats::NameOf(c.difference.method), "paired-t");
  EXPECT_DOUBLE_EQ(c.test.p, 2.0 / 64);
  EXPECT_EQ(c.verdict, Verdict::kAhead);
}

TEST(StudyAggregateTest, FivePairsAreNotPairedBecauseTheirTestCannotReachFivePercent) {
  const std::vector<StudyRunResult> results = Playground({52, 62.5, 71.5, 82, 92}, {50, 60, 70, 80, 90});
  const auto a = Aggregate(TwoMethods({1, 2, 3, 4, 5}), Scenarios({"playground"}), results);
  ASSERT_TRUE(a.ok());
  EXPECT_LT(a->pairing[0].variance_ratio, 0.01);
  EXPECT_FALSE(a->pairing[0].paired_test_reaches_alpha);  // 2/32 = 0.0625
  EXPECT_FALSE(a->pairing[0].paired);
  EXPECT_GT(a->scenarios[0].methods[0].success_difference.test.p, 0.5);  // the seeds' spread hides 2 points
  Study paired = TwoMethods({1, 2, 3, 4, 5});
  paired.mutable_statistics()->set_pairing(StudyStatistics::PAIRED);
  const auto forced = Aggregate(paired, Scenarios({"playground"}), results);
  ASSERT_TRUE(forced.ok());
  const Comparison& c = forced->scenarios[0].methods[0].success_difference;
  EXPECT_TRUE(c.paired);
  EXPECT_DOUBLE_EQ(c.test.p, 2.0 / 32);  // every difference positive: 2 of 32 sign patterns
  EXPECT_EQ(c.verdict, Verdict::kNoDifference);
}

TEST(StudyAggregateTest, TheAdjustmentRunsOverTheSuitesScenarios) {
  // Two scenarios, both 2 / 252 unadjusted; Holm multiplies the smaller by 2, BH keeps both.
  std::vector<StudyRunResult> results;
  for (uint64_t s = 1; s <= 5; ++s) {
    results.push_back(Result("CFS", s, {{"playground", 0.90 + 0.01 * s}, {"forest", 0.80 + 0.01 * s}}));
    results.push_back(Result("SAC+RAE", s, {{"playground", 0.86 - 0.01 * s}, {"forest", 0.76 - 0.01 * s}}));
  }
  Study study = TwoMethods({1, 2, 3, 4, 5});
  const auto bh = Aggregate(study, Scenarios({"playground", "forest"}), results);
  ASSERT_TRUE(bh.ok());
  EXPECT_EQ(bh->family_size, 2);
  EXPECT_DOUBLE_EQ(bh->scenarios[1].methods[0].success_difference.p_adjusted, 2.0 / 252);
  study.mutable_statistics()->set_adjustment(StudyStatistics::HOLM);
  const auto holm = Aggregate(study, Scenarios({"playground", "forest"}), results);
  ASSERT_TRUE(holm.ok());
  EXPECT_DOUBLE_EQ(holm->scenarios[1].methods[0].success_difference.p_adjusted, 4.0 / 252);
}

TEST(StudyAggregateTest, ASeedThatFailsIsCountedAgainstItsOwnPlayground) {
  // CFS seed 2 flies the forest at 25 % (its playground: 92 %); the others hold 85 of 90 %.
  std::vector<StudyRunResult> results;
  for (uint64_t s = 1; s <= 5; ++s) {
    results.push_back(Result("CFS", s, {{"playground", s == 2 ? 0.92 : 0.90}, {"forest", s == 2 ? 0.25 : 0.85}}));
    results.push_back(Result("SAC+RAE", s, {{"playground", 0.9}, {"forest", 0.88}}));
  }
  const auto a = Aggregate(TwoMethods({1, 2, 3, 4, 5}), Scenarios({"playground", "forest"}), results);
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(a->options.reference_scenario(), "playground");  // the suite's first by default
  const MethodAggregate& cfs = a->scenarios[1].methods[0];
  EXPECT_EQ(cfs.failures.failed, 1);
  EXPECT_EQ(cfs.failures.seeds, 5);
  EXPECT_NEAR(cfs.failures.fraction.low, 0.005050763, 1e-8);  // Clopper-Pearson, 1 of 5
  EXPECT_NEAR(cfs.failures.fraction.high, 0.7164179, 1e-6);
  EXPECT_EQ(cfs.worst_seed, 2u);
  EXPECT_DOUBLE_EQ(cfs.worst_success, 25);
  EXPECT_DOUBLE_EQ(cfs.median_success, 85);
  EXPECT_EQ(a->scenarios[1].methods[1].failures.failed, 0);
  const std::vector<SeedsNeeded> needed = SeedsNeededPerScenario(*a);
  ASSERT_EQ(needed.size(), 2u);
  EXPECT_GT(needed[1].seeds, needed[0].seeds);  // the failing seed's spread needs more seeds
}

TEST(StudyAggregateTest, AReferenceScenarioOutsideTheSuiteIsRefused) {
  Study study = TwoMethods({1});
  study.mutable_statistics()->set_reference_scenario("moon");
  const auto a = Aggregate(study, Scenarios({"playground"}), Playground({90}, {80}));
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.status().message().find("statistics.reference_scenario = \"moon\""), std::string::npos);
}

}  // namespace
}  // namespace cfsnav::actor::eval
