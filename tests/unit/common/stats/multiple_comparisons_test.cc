#include "common/stats/multiple_comparisons.h"

#include <cmath>

#include <gtest/gtest.h>

namespace cfsnav::stats {
namespace {

TEST(MultipleComparisonsTest, HolmAndBenjaminiHochbergWorkedByHand) {
  const double nan = std::nan("");
  // Sorted: 0.01, 0.03, 0.04, 0.5 (m = 4; the NaN is not in the family).
  const std::vector<double> p = {0.01, 0.04, nan, 0.03, 0.5};
  // Holm: 4 x 0.01, 3 x 0.03, max(2 x 0.04, 0.09), max(0.5, ...).
  const std::vector<double> holm = AdjustPValues(p, Adjustment::kHolm);
  EXPECT_DOUBLE_EQ(holm[0], 0.04);
  EXPECT_DOUBLE_EQ(holm[3], 0.09);
  EXPECT_DOUBLE_EQ(holm[1], 0.09);
  EXPECT_DOUBLE_EQ(holm[4], 0.5);
  EXPECT_TRUE(std::isnan(holm[2]));
  // BH: 0.5 x 4/4, 0.04 x 4/3, min(0.03 x 4/2, 0.0533), 0.01 x 4.
  const std::vector<double> bh = AdjustPValues(p, Adjustment::kBenjaminiHochberg);
  EXPECT_DOUBLE_EQ(bh[4], 0.5);
  EXPECT_NEAR(bh[1], 0.04 * 4 / 3, 1e-15);
  EXPECT_NEAR(bh[3], 0.04 * 4 / 3, 1e-15);
  EXPECT_DOUBLE_EQ(bh[0], 0.04);
  EXPECT_EQ(AdjustPValues(p, Adjustment::kNone)[1], 0.04);
  EXPECT_EQ(NameOf(Adjustment::kBenjaminiHochberg), "Benjamini-Hochberg");
}

TEST(MultipleComparisonsTest, AdjustedPValuesNeverExceedOne) {
  for (const Adjustment a : {Adjustment::kHolm, Adjustment::kBenjaminiHochberg}) {
    for (double v : AdjustPValues({0.6, 0.7, 0.9}, a)) EXPECT_LE(v, 1);
  }
}

}  // namespace
}  // namespace cfsnav::stats
