#include "common/plot/smoothing.h"

#include <cmath>

#include <gtest/gtest.h>

namespace cfsnav::plot {
namespace {

TEST(SmoothingTest, SmoothingIsTensorBoardsDebiasedMovingAverage) {
  const std::vector<double> v = {10, 0, 10, std::nan(""), 0};
  EXPECT_EQ(SmoothEma(v, 0)[2], 10);  // weight 0: the values themselves
  const std::vector<double> s = SmoothEma(v, 0.5);
  EXPECT_DOUBLE_EQ(s[0], 10);                          // debiased: the first value, not 5
  EXPECT_DOUBLE_EQ(s[1], (0.5 * 5 + 0) / (1 - 0.25));  // (last * w + (1 - w) * v) / (1 - w^n)
  EXPECT_TRUE(std::isnan(s[3]));                       // a gap stays a gap
  EXPECT_DOUBLE_EQ(s[4], ((0.5 * (0.5 * 5 + 0) + 5) * 0.5) / (1 - 0.0625));
  const std::vector<double> constant = SmoothEma(std::vector<double>(20, 3.0), 0.9);
  for (double c : constant) EXPECT_NEAR(c, 3.0, 1e-12);
}

}  // namespace
}  // namespace cfsnav::plot
