#include "common/stats/power.h"

#include <gtest/gtest.h>

namespace cfsnav::stats {
namespace {

TEST(PowerTest, SeedsMatchTheTextbookSampleSizes) {
  // Cohen's tables (two-sided, alpha 0.05, power 0.8): effect 0.5 needs 64 per group, 0.8 needs
  // 26, 1.0 needs 17 (the exact noncentral t; the approximation lands within one).
  EXPECT_NEAR(SeedsForDifference(10, 5), 64, 1);
  EXPECT_NEAR(SeedsForDifference(10, 8), 26, 1);
  EXPECT_NEAR(SeedsForDifference(10, 10), 17, 1);
  EXPECT_EQ(SeedsForDifference(0, 5), 2);
  EXPECT_EQ(SeedsForDifference(10, 0), -1);
  EXPECT_EQ(SeedsForDifference(100, 0.01, 0.05, 0.8, 1000), -1);  // more than the cap
}

TEST(PowerTest, PowerGrowsWithSeedsAndFallsWithAStricterLevel) {
  EXPECT_LT(PowerOfTwoSampleTest(10, 5, 5), PowerOfTwoSampleTest(10, 5, 20));
  EXPECT_GT(PowerOfTwoSampleTest(10, 5, 20), PowerOfTwoSampleTest(10, 5, 20, 0.002));
  EXPECT_GE(SeedsForDifference(10, 5, 0.002), SeedsForDifference(10, 5));
  EXPECT_NEAR(PowerOfTwoSampleTest(10, 5, SeedsForDifference(10, 5)), 0.8, 0.02);
}

}  // namespace
}  // namespace cfsnav::stats
