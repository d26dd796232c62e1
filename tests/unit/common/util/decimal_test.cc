#include "common/util/decimal.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

namespace cfsnav {
namespace {

TEST(ShortestDecimalTest, ShortestTextThatReadsBackExactly) {
  EXPECT_EQ(ShortestDecimal(0.5), "0.5");
  EXPECT_EQ(ShortestDecimal(3), "3");
  EXPECT_EQ(ShortestDecimal(0.1 + 0.2), "0.30000000000000004");
  for (const double v : {1.0 / 3.0, 2.0 / 7.0 * 1e-9, -1234.5678e10}) EXPECT_EQ(std::stod(ShortestDecimal(v)), v);
  EXPECT_EQ(ShortestDecimal(std::nan("")), "null");
  EXPECT_EQ(ShortestDecimal(-INFINITY), "null");
}

}  // namespace
}  // namespace cfsnav
