#include "common/stats/permutation_test.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace cfsnav::stats {
namespace {

TEST(PermutationTestTest, ThePairedTestWorkedByHand) {
  // Differences 1, 2, 3, -0.5: sum 5.5. Of the 16 sign patterns, |sum| >= 5.5 for the observed
  // one, all flipped, and the two with -0.5 flipped (6.5, -6.5): p = 4/16.
  const PermutationTest t = PairedPermutationTest({1, 2, 3, -0.5});
  EXPECT_TRUE(t.exact);
  EXPECT_EQ(t.relabelings, 16);
  EXPECT_DOUBLE_EQ(t.p, 0.25);
  EXPECT_DOUBLE_EQ(t.smallest_p, 2.0 / 16);
}

TEST(PermutationTestTest, FiveSeedsPairedCanNeverReachFivePercent) {
  const PermutationTest t = PairedPermutationTest({10, 11, 12, 13, 14});  // all far from 0
  EXPECT_DOUBLE_EQ(t.p, 2.0 / 32);
  EXPECT_GT(t.smallest_p, 0.05);
}

TEST(PermutationTestTest, TheTwoSampleTestWorkedByHand) {
  // 3, 4, 5 against 1, 2: mean difference 2.5. Of the C(5, 3) = 10 labelings, only the observed
  // one and its mirror (1, 2, 3 against 4, 5: -2.5) are as extreme: p = 2/10.
  const PermutationTest t = TwoSamplePermutationTest({3, 4, 5}, {1, 2});
  EXPECT_TRUE(t.exact);
  EXPECT_EQ(t.relabelings, 10);
  EXPECT_DOUBLE_EQ(t.p, 0.2);
  // Five seeds against five, wholly separated: 2 of 252.
  const PermutationTest five = TwoSamplePermutationTest({6, 7, 8, 9, 10}, {1, 2, 3, 4, 5});
  EXPECT_EQ(five.relabelings, 252);
  EXPECT_DOUBLE_EQ(five.p, 2.0 / 252);
  EXPECT_DOUBLE_EQ(five.smallest_p, 2.0 / 252);
  EXPECT_DOUBLE_EQ(TwoSamplePermutationTest({1, 2}, {1, 2}).p, 1);
  EXPECT_TRUE(std::isnan(TwoSamplePermutationTest({}, {1, 2}).p));
}

TEST(PermutationTestTest, TheSampledTestAgreesWithTheExactOne) {
  const std::vector<double> a = {0.9, 0.85, 0.7, 0.95, 0.8, 0.75}, b = {0.6, 0.8, 0.65, 0.7, 0.5, 0.72};
  const PermutationTest exact = TwoSamplePermutationTest(a, b);
  const PermutationTest sampled = TwoSamplePermutationTest(a, b, /*max_exact=*/10, /*draws=*/100000);
  ASSERT_TRUE(exact.exact);
  ASSERT_FALSE(sampled.exact);
  EXPECT_NEAR(sampled.p, exact.p, 0.005);  // 4 standard errors at p ~ 0.02
  const std::vector<double> d = {1, -0.2, 0.7, 0.4, 0.9, -0.1, 0.3};
  EXPECT_NEAR(PairedPermutationTest(d, 10, 100000).p, PairedPermutationTest(d).p, 0.006);
}

TEST(PermutationTestTest, UnderNoDifferenceItRejectsAtMostFivePercentOfTheTime) {
  // Its error rate holds at 5 seeds against 5, with a failing seed's skew in the data.
  std::mt19937_64 rng(3);
  std::bernoulli_distribution fails(0.2);
  std::normal_distribution<double> good(90, 3);
  const auto seed = [&] { return fails(rng) ? 30.0 : good(rng); };
  int rejected = 0;
  const int studies = 3000;
  for (int k = 0; k < studies; ++k) {
    std::vector<double> a, b;
    for (int s = 0; s < 5; ++s) a.push_back(seed()), b.push_back(seed());
    if (TwoSamplePermutationTest(a, b).p < 0.05) ++rejected;
  }
  EXPECT_LE(static_cast<double>(rejected) / studies, 0.05 + 0.012);  // 3 standard errors
}

}  // namespace
}  // namespace cfsnav::stats
