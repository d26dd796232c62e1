#include "common/plot/intervals.h"

#include <cmath>

#include <gtest/gtest.h>

namespace cfsnav::plot {
namespace {

TEST(IntervalsTest, SmoothingIsTensorBoardsDebiasedMovingAverage) {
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

TEST(IntervalsTest, TheWilsonIntervalMatchesItsFormula) {
  const Interval i = WilsonInterval(8, 10);  // known: [0.490, 0.943]
  EXPECT_NEAR(i.low, 0.4902, 1e-4);
  EXPECT_NEAR(i.high, 0.9433, 1e-4);
  const Interval all = WilsonInterval(40, 40);
  EXPECT_NEAR(all.high, 1.0, 1e-12);
  EXPECT_NEAR(all.low, 0.9124, 1e-4);
  const Interval none = WilsonInterval(0, 0);
  EXPECT_EQ(none.low, 0);
  EXPECT_EQ(none.high, 1);
}

TEST(IntervalsTest, TheMeanOverSeedsHasItsStudentTInterval) {
  EXPECT_DOUBLE_EQ(StudentT95(1), 12.706);
  EXPECT_DOUBLE_EQ(StudentT95(4), 2.776);
  EXPECT_NEAR(StudentT95(60), 2.000, 2e-3);
  EXPECT_NEAR(StudentT95(100000), 1.95997, 1e-4);
  const MeanInterval m = MeanWithInterval({1, 2, 3, std::nan("")});
  EXPECT_EQ(m.n, 3);
  EXPECT_DOUBLE_EQ(m.mean, 2);
  EXPECT_NEAR(m.high - m.mean, 4.303 / std::sqrt(3.0), 1e-12);  // sd 1, t(2) = 4.303
  EXPECT_DOUBLE_EQ(m.mean - m.low, m.high - m.mean);
  const MeanInterval one = MeanWithInterval({5});
  EXPECT_EQ(one.low, 5);
  EXPECT_EQ(one.high, 5);
  EXPECT_EQ(MeanWithInterval({}).n, 0);
}

}  // namespace
}  // namespace cfsnav::plot
