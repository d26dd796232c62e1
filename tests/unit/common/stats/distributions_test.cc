#include "common/stats/distributions.h"

#include <cmath>

#include <gtest/gtest.h>

namespace cfsnav::stats {
namespace {

TEST(DistributionsTest, TheRegularizedBetaMatchesClosedForms) {
  // I_x(1, 1) = x; I_x(a, 1) = x^a; I_x(1, b) = 1 - (1 - x)^b; I_x(a, b) = 1 - I_(1-x)(b, a).
  EXPECT_NEAR(RegularizedBeta(0.3, 1, 1), 0.3, 1e-13);
  EXPECT_NEAR(RegularizedBeta(0.3, 3, 1), 0.027, 1e-13);
  EXPECT_NEAR(RegularizedBeta(0.3, 1, 4), 1 - std::pow(0.7, 4), 1e-13);
  EXPECT_NEAR(RegularizedBeta(0.8, 2.5, 7.5), 1 - RegularizedBeta(0.2, 7.5, 2.5), 1e-13);
  EXPECT_EQ(RegularizedBeta(0, 2, 2), 0);
  EXPECT_EQ(RegularizedBeta(1, 2, 2), 1);
}

TEST(DistributionsTest, TheNormalQuantileInvertsItsCdf) {
  EXPECT_NEAR(NormalQuantile(0.975), 1.959963984540054, 1e-12);
  EXPECT_NEAR(NormalQuantile(0.8), 0.8416212335729143, 1e-12);
  EXPECT_NEAR(NormalQuantile(0.5), 0, 1e-12);
  EXPECT_NEAR(NormalCdf(-1.959963984540054), 0.025, 1e-12);
  EXPECT_TRUE(std::isinf(NormalQuantile(1)));
}

TEST(DistributionsTest, StudentTQuantilesMatchThePrintedTables) {
  // Two-sided 95 % (the 0.975 quantile), from any printed t table.
  EXPECT_NEAR(StudentTQuantile(0.975, 1), 12.7062, 1e-4);
  EXPECT_NEAR(StudentTQuantile(0.975, 2), 4.3027, 1e-4);
  EXPECT_NEAR(StudentTQuantile(0.975, 4), 2.7764, 1e-4);
  EXPECT_NEAR(StudentTQuantile(0.975, 30), 2.0423, 1e-4);
  EXPECT_NEAR(StudentTQuantile(0.975, 1e7), 1.95997, 1e-4);
  EXPECT_NEAR(StudentTQuantile(0.8, 8), 0.8889, 1e-4);
  EXPECT_NEAR(StudentTQuantile(0.025, 4), -2.7764, 1e-4);
  // Cauchy (1 degree of freedom) has a closed-form CDF: 1/2 + atan(t) / pi.
  EXPECT_NEAR(StudentTCdf(3, 1), 0.5 + std::atan(3.0) / M_PI, 1e-12);
  EXPECT_NEAR(StudentTCdf(StudentTQuantile(0.9, 6.5), 6.5), 0.9, 1e-12);  // Welch: fractional dof
}

TEST(DistributionsTest, TheClopperPearsonIntervalMatchesKnownValues) {
  // 1 of 5 seeds: [0.00505, 0.71642] (the beta quantiles, as R's binom.test prints them).
  const Interval one_of_five = ClopperPearsonInterval(1, 5);
  EXPECT_NEAR(one_of_five.low, 0.005050763, 1e-8);
  EXPECT_NEAR(one_of_five.high, 0.7164179, 1e-6);
  // 0 of n: [0, 1 - 0.025^(1/n)]; n of n: [0.025^(1/n), 1].
  const Interval none = ClopperPearsonInterval(0, 5);
  EXPECT_EQ(none.low, 0);
  EXPECT_NEAR(none.high, 1 - std::pow(0.025, 0.2), 1e-10);
  const Interval all = ClopperPearsonInterval(3, 3);
  EXPECT_NEAR(all.low, std::pow(0.025, 1.0 / 3), 1e-10);
  EXPECT_EQ(all.high, 1);
  EXPECT_EQ(ClopperPearsonInterval(0, 0).high, 1);
}

TEST(DistributionsTest, TheWilsonIntervalMatchesItsFormula) {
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

}  // namespace
}  // namespace cfsnav::stats
