#include "actor/env/episode_metrics.h"

#include <cmath>

#include <gtest/gtest.h>

namespace cfsnav::actor::env {
namespace {

UavEpisode Flight(int episode, Outcome outcome, double path, double line, double time) {
  UavEpisode e;
  e.episode = episode;
  e.outcome = outcome;
  e.path_length = path;
  e.straight_line = line;
  e.flight_time = time;
  return e;
}

TEST(EpisodeMetricsTest, SplAndExtraDistanceOnHandMadePaths) {
  // Straight 10 m flown as two legs of a 6-8-10 right triangle: 6 + 8 = 14 m.
  const UavEpisode detour = Flight(0, Outcome::kArrived, 14.0, 10.0, 14.0);
  EXPECT_NEAR(detour.Spl(), 10.0 / 14.0, 1e-12);
  EXPECT_NEAR(detour.ExtraDistance(), 4.0, 1e-12);
  EXPECT_NEAR(detour.AverageSpeed(), 1.0, 1e-12);
  // A straight flight scores 1, and so does one that stops at the arrival radius (p < l):
  // its extra distance is then negative, down to -goal_radius.
  EXPECT_DOUBLE_EQ(Flight(0, Outcome::kArrived, 10.0, 10.0, 8.0).Spl(), 1.0);
  EXPECT_DOUBLE_EQ(Flight(0, Outcome::kArrived, 9.6, 10.0, 8.0).Spl(), 1.0);
  EXPECT_NEAR(Flight(0, Outcome::kArrived, 9.6, 10.0, 8.0).ExtraDistance(), -0.4, 1e-12);
  // A failure scores 0 however short.
  EXPECT_DOUBLE_EQ(Flight(0, Outcome::kObstacleCollision, 3.0, 10.0, 2.0).Spl(), 0.0);
}

TEST(EpisodeMetricsTest, SummaryAveragesAsThePaper) {
  // Two episodes of three UAVs.
  const std::vector<UavEpisode> e = {
      Flight(0, Outcome::kArrived, 14.0, 10.0, 14.0),        // SPL 0.714, extra 4, speed 1
      Flight(0, Outcome::kArrived, 10.0, 10.0, 5.0),         // SPL 1, extra 0, speed 2
      Flight(0, Outcome::kUavCollision, 3.0, 8.0, 1.0),      // speed 3
      Flight(1, Outcome::kTimeout, 20.0, 8.0, 40.0),         // speed 0.5
      Flight(1, Outcome::kSceneryCollision, 1.0, 8.0, 2.0),  // speed 0.5
      Flight(1, Outcome::kLeftVolume, 2.0, 8.0, 4.0),        // speed 0.5
  };
  const MetricsSummary s = Summarise(e);
  EXPECT_EQ(s.uavs, 6);
  EXPECT_EQ(s.episodes, 2);
  EXPECT_DOUBLE_EQ(s.success_rate, 2.0 / 6.0);
  EXPECT_DOUBLE_EQ(s.collision_rate, 2.0 / 6.0);  // the UAV and the scenery collision
  EXPECT_DOUBLE_EQ(s.rate(Outcome::kUavCollision), 1.0 / 6.0);
  EXPECT_DOUBLE_EQ(s.rate(Outcome::kSceneryCollision), 1.0 / 6.0);
  EXPECT_DOUBLE_EQ(s.rate(Outcome::kLeftVolume), 1.0 / 6.0);
  EXPECT_DOUBLE_EQ(s.rate(Outcome::kTimeout), 1.0 / 6.0);
  EXPECT_DOUBLE_EQ(s.rate(Outcome::kObstacleCollision), 0.0);
  EXPECT_NEAR(s.spl, (10.0 / 14.0 + 1.0) / 6.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.extra_distance_mean, 2.0);
  EXPECT_DOUBLE_EQ(s.extra_distance_std, 2.0);
  // Per episode first: (1 + 2 + 3) / 3 = 2 and (0.5 * 3) / 3 = 0.5; then across episodes.
  EXPECT_DOUBLE_EQ(s.speed_mean, 1.25);
  EXPECT_DOUBLE_EQ(s.speed_std, 0.75);
}

TEST(EpisodeMetricsTest, OutcomeNamesRoundTrip) {
  for (int k = 0; k < kOutcomes; ++k) {
    const auto o = static_cast<Outcome>(k);
    const auto parsed = ParseOutcome(OutcomeName(o));
    ASSERT_TRUE(parsed.ok());
    EXPECT_EQ(*parsed, o);
  }
  const auto bad = ParseOutcome("crashed");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("\"crashed\""), std::string::npos);
}

}  // namespace
}  // namespace cfsnav::actor::env
