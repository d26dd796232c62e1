#include "common/stats/intervals.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace cfsnav::stats {
namespace {

TEST(IntervalsTest, TheMeanOverSeedsHasItsStudentTInterval) {
  const MeanInterval m = MeanWithInterval({1, 2, 3, std::nan("")});
  EXPECT_EQ(m.n, 3);
  EXPECT_DOUBLE_EQ(m.mean, 2);
  EXPECT_NEAR(m.high - m.mean, 4.302653 / std::sqrt(3.0), 1e-6);  // sd 1, t(2) = 4.302653
  EXPECT_DOUBLE_EQ(m.mean - m.low, m.high - m.mean);
  EXPECT_EQ(NameOf(m.method), "t");
  const MeanInterval one = MeanWithInterval({5});
  EXPECT_EQ(one.low, 5);
  EXPECT_EQ(one.high, 5);
  EXPECT_EQ(MeanWithInterval({}).n, 0);
}

TEST(IntervalsTest, TheRateIntervalIsTheLogitTIntervalWorkedByHand) {
  // 8, 9 and 7 of 10: corrected (k + 0.5) / 11, log-odds 1.22378, 1.84583, 0.76214; their
  // mean 1.27725 and sd 0.54382; t(2) = 4.302653: [1.27725 -+ 1.35091], mapped back.
  const MeanInterval r = RateWithInterval({{0.8, 10}, {0.9, 10}, {0.7, 10}});
  EXPECT_EQ(r.n, 3);
  EXPECT_NEAR(r.mean, 0.8, 1e-12);  // the plain mean of the rates
  EXPECT_NEAR(r.low, 0.4815901, 1e-6);
  EXPECT_NEAR(r.high, 0.9326525, 1e-6);
  EXPECT_EQ(NameOf(r.method), "logit-t");
}

TEST(IntervalsTest, ARateIntervalNeverLeavesZeroToOne) {
  // Two seeds at 100 % and 50 %: the t interval of the rates is 75 [-243, 393] (%); the logit
  // one stays inside [0, 100].
  const MeanInterval two = RateWithInterval({{1.0, 160}, {0.5, 160}});
  EXPECT_LT(MeanWithInterval({1.0, 0.5}).low, 0);
  EXPECT_GE(two.low, 0);
  EXPECT_LE(two.high, 1);
  EXPECT_LT(two.low, 1e-10);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> rate(0, 1);
  std::uniform_int_distribution<int> seeds(2, 6), trials(1, 200);
  for (int k = 0; k < 2000; ++k) {
    std::vector<RateSample> s(static_cast<std::size_t>(seeds(rng)));
    for (RateSample& x : s) {
      x.trials = trials(rng);
      x.rate = k % 3 == 0 ? (k % 2 == 0 ? 0.0 : 1.0) : std::round(rate(rng) * x.trials) / x.trials;
    }
    const MeanInterval m = RateWithInterval(s);
    ASSERT_GE(m.low, 0) << k;
    ASSERT_LE(m.high, 1) << k;
    ASSERT_LE(m.low, m.high) << k;
  }
}

TEST(IntervalsTest, SeedsAllAtZeroGiveAnIntervalThatHoldsZero) {
  const MeanInterval zero = RateWithInterval({{0, 160}, {0, 160}, {0, 160}});
  EXPECT_EQ(zero.mean, 0);
  EXPECT_EQ(zero.low, 0);
  EXPECT_GT(zero.high, 0);
  const MeanInterval all = RateWithInterval({{1, 160}, {1, 160}});
  EXPECT_EQ(all.high, 1);
  EXPECT_EQ(RateWithInterval({{0.5, 0}, {2.0, 10}}).n, 0);  // no trials, a rate above 1: left out
}

TEST(IntervalsTest, TheRateIntervalCoversTheTypicalSeedNinetyFivePercentOfTheTime) {
  // The model behind it: seeds' log-odds normal around logit(0.85) (sd 0.6), each seed measured
  // over 160 UAV-episodes. 4000 studies of 5 seeds: coverage of the typical seed's rate within
  // 95 % +- 1.5 points (its standard error is 0.34 points; the correction and the episodes'
  // noise cost a little).
  std::mt19937_64 rng(11);
  std::normal_distribution<double> log_odds(std::log(0.85 / 0.15), 0.6);
  int covered = 0;
  const int studies = 4000;
  for (int k = 0; k < studies; ++k) {
    std::vector<RateSample> s;
    for (int seed = 0; seed < 5; ++seed) {
      const double p = 1 / (1 + std::exp(-log_odds(rng)));
      std::binomial_distribution<int> episodes(160, p);
      s.push_back({episodes(rng) / 160.0, 160});
    }
    const MeanInterval m = RateWithInterval(s);
    if (m.low <= 0.85 && 0.85 <= m.high) ++covered;
  }
  EXPECT_NEAR(static_cast<double>(covered) / studies, 0.95, 0.015);
}

TEST(IntervalsTest, WelchsIntervalWorkedByHand) {
  // Equal sizes and variances: 4 degrees of freedom, se sqrt(2/3), t(4) = 2.776445.
  const MeanInterval d = DifferenceOfMeans({1, 2, 3}, {4, 5, 6});
  EXPECT_DOUBLE_EQ(d.mean, -3);
  EXPECT_NEAR(d.high - d.mean, 2.776445 * std::sqrt(2.0 / 3), 1e-5);
  EXPECT_EQ(d.n, 3);
  EXPECT_EQ(NameOf(d.method), "welch-t");
  const MeanInterval one = DifferenceOfMeans({1}, {4, 5});
  EXPECT_EQ(one.low, one.high);
  EXPECT_EQ(NameOf(MeanOfPairedDifferences({1, 2}).method), "paired-t");
  const MeanInterval percent = Scaled(RateWithInterval({{0.8, 10}, {0.9, 10}, {0.7, 10}}), 100);
  EXPECT_NEAR(percent.mean, 80, 1e-10);
  EXPECT_NEAR(percent.high, 93.26525, 1e-4);
}

}  // namespace
}  // namespace cfsnav::stats
