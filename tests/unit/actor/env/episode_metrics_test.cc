#include "actor/env/episode_metrics.h"

#include <cmath>

#include <gtest/gtest.h>

namespace cfsnav::actor::env {
namespace {

TEST(EpisodeMetricsTest, SplAndExtraDistanceOnHandMadePaths) {
  // Straight 10 m flown as a 6-8-10 detour... as two legs of a right triangle: 6 + 8 = 14 m.
  UavEpisode detour{true, false, 14.0, 10.0, 14.0};
  EXPECT_NEAR(detour.Spl(), 10.0 / 14.0, 1e-12);
  EXPECT_NEAR(detour.ExtraDistance(), 4.0, 1e-12);
  EXPECT_NEAR(detour.AverageSpeed(), 1.0, 1e-12);
  // A straight flight scores 1; a failure 0 however short.
  EXPECT_DOUBLE_EQ((UavEpisode{true, false, 10.0, 10.0, 8.0}).Spl(), 1.0);
  EXPECT_DOUBLE_EQ((UavEpisode{false, true, 3.0, 10.0, 2.0}).Spl(), 0.0);
}

TEST(EpisodeMetricsTest, SummaryAveragesAsThePaper) {
  const std::vector<UavEpisode> e = {
      {true, false, 14.0, 10.0, 14.0},  // SPL 0.714, extra 4, speed 1
      {true, false, 10.0, 10.0, 5.0},   // SPL 1, extra 0, speed 2
      {false, true, 3.0, 8.0, 2.0},     // failure
      {false, false, 20.0, 8.0, 30.0},  // truncated
  };
  const MetricsSummary s = Summarise(e);
  EXPECT_EQ(s.uavs, 4);
  EXPECT_DOUBLE_EQ(s.success_rate, 0.5);
  EXPECT_DOUBLE_EQ(s.collision_rate, 0.25);
  EXPECT_NEAR(s.spl, (10.0 / 14.0 + 1.0) / 4.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.extra_distance_mean, 2.0);
  EXPECT_DOUBLE_EQ(s.extra_distance_std, 2.0);
  EXPECT_DOUBLE_EQ(s.speed_mean, 1.5);
  EXPECT_DOUBLE_EQ(s.speed_std, 0.5);
}

}  // namespace
}  // namespace cfsnav::actor::env
