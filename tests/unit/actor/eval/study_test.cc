#include "actor/eval/study.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "tests/support/study_results.h"

namespace cfsnav::actor::eval {
namespace {

TEST(StudyTest, TheShippedSmokeStudyLoads) {
  const auto study = LoadStudy("configs/study/smoke.pbtxt");
  ASSERT_TRUE(study.ok()) << study.status().message();
  EXPECT_EQ(study->method_size(), 2);
  EXPECT_EQ(LayoutOf(*study).RunDir("CFS", 2), "runs/study/smoke/runs/CFS/seed2");
  EXPECT_EQ(LayoutOf(*study).ResultFile("CFS", 2), "runs/study/smoke/eval/CFS/seed2.pbtxt");
}

TEST(StudyTest, BadStatisticsOptionsAreRefusedByName) {
  const std::string base = "name: \"t\" method { label: \"A\" config: \"c\" } seeds: 1 max_updates: 10 ";
  for (const auto& [field, text] : std::vector<std::pair<std::string, std::string>>{
           {"statistics.alpha = 0.7", "statistics { alpha: 0.7 }"},
           {"statistics.min_seeds_for_verdict = 1", "statistics { min_seeds_for_verdict: 1 }"},
           {"statistics.failure_fraction = 0", "statistics { failure_fraction: 0 }"},
           {"statistics.power_difference = -5", "statistics { power_difference: -5 }"}}) {
    const auto study = ParseStudy(base + text, "s.pbtxt");
    ASSERT_FALSE(study.ok()) << text;
    EXPECT_NE(study.status().message().find(field), std::string::npos) << study.status().message();
  }
  EXPECT_TRUE(ParseStudy(base + "statistics { pairing: UNPAIRED adjustment: HOLM }", "s.pbtxt").ok());
}

TEST(StudyTest, AKeptResultIsCheckedFieldByField) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("study_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string file = (dir / "seed2.pbtxt").string();
  const auto with = [&](const std::string& scenario) {
    std::ofstream(file) << "method: \"CFS\" seed: 2 scenario { " << scenario << " }";
    return LoadRunResult(file, "CFS", 2);
  };
  EXPECT_TRUE(with("scenario: \"playground\" uav_episodes: 160 success: 0.9 spl: 0.8").ok());
  for (const auto& [text, field] : std::vector<std::pair<std::string, std::string>>{
           {"scenario: \"forest\" uav_episodes: 160 success: 1.5 spl: 0.8", "(\"forest\").success = 1.5"},
           {"scenario: \"forest\" uav_episodes: 0 success: 0.5 spl: 0.4", "uav_episodes = 0"},
           {"scenario: \"forest\" uav_episodes: 8 success: 0.5 spl: nan", "spl = null"}}) {
    const auto r = with(text);
    ASSERT_FALSE(r.ok()) << text;
    EXPECT_NE(r.status().message().find(field), std::string::npos) << r.status().message();
    EXPECT_NE(r.status().message().find(file), std::string::npos) << r.status().message();
  }
  const auto other_seed = LoadRunResult(file, "CFS", 3);
  ASSERT_FALSE(other_seed.ok());
  EXPECT_NE(other_seed.status().message().find("seed = 2"), std::string::npos);
  std::filesystem::remove_all(dir);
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
  Study a = cfsnav::testing::TwoMethods({1, 2, 3}), b = cfsnav::testing::TwoMethods({1, 2, 3});
  b.add_seeds(4);
  b.set_max_updates(500);
  EXPECT_EQ(StudyIdentity(a), StudyIdentity(b));
  b.mutable_method(0)->add_set("sac.batch_size=32");
  EXPECT_NE(StudyIdentity(a), StudyIdentity(b));
}

}  // namespace
}  // namespace cfsnav::actor::eval
