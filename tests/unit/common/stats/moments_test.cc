#include "common/stats/moments.h"

#include <cmath>

#include <gtest/gtest.h>

namespace cfsnav::stats {
namespace {

TEST(MomentsTest, TheMomentsWorkedByHand) {
  const double nan = std::nan("");
  EXPECT_DOUBLE_EQ(Mean({1, 2, 6, nan}), 3);
  EXPECT_DOUBLE_EQ(Variance({1, 2, 6, nan}), 7);  // (4 + 1 + 9) / 2
  EXPECT_TRUE(std::isnan(Variance({4})));
  EXPECT_TRUE(std::isnan(Mean({})));
  EXPECT_EQ(Finite({1, nan, 2}), (std::vector<double>{1, 2}));
}

TEST(MomentsTest, TheCorrelationIsPearsonsAndNeedsThreeFinitePairs) {
  EXPECT_NEAR(Correlation({1, 2, 3}, {2, 4, 6}), 1, 1e-15);
  EXPECT_NEAR(Correlation({1, 2, 3}, {3, 2, 1}), -1, 1e-15);
  EXPECT_NEAR(Correlation({1, 2, 3, 4}, {1, 3, 2, 4}), 0.8, 1e-15);  // sab 4, saa = sbb = 5
  EXPECT_TRUE(std::isnan(Correlation({1, 2}, {1, 2})));
  EXPECT_TRUE(std::isnan(Correlation({1, 2, 3}, {5, 5, 5})));                 // a constant side
  EXPECT_NEAR(Correlation({1, 2, 3, std::nan("")}, {1, 2, 3, 4}), 1, 1e-15);  // the NaN's pair left out
}

}  // namespace
}  // namespace cfsnav::stats
