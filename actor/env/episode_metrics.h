// The paper's metrics (Performance Metrics) over episode outcomes, per UAV and aggregated.
//
// Outcome (common/metrics/episode_outcome.h owns the list and its names): how a UAV's episode
// ended. Success is kArrived: within goal_radius of the goal
// without a collision within the step limit. The failures are told apart: a collision with a
// UAV, an obstacle or scenery (the three the paper counts as collisions), ground contact,
// leaving the flight volume (through a wall or the ceiling, which follows the ground), or the
// step limit (time-out). Every failure but the time-out ends the UAV's episode at once.
//
// Metrics, over the UAV-episodes of a scenario:
//   success rate   arrived / all
//   collision rate (UAV + obstacle + scenery collisions) / all; every outcome has its rate
//   SPL            mean over all of S * l / max(p, l): l the straight start-goal distance, p
//                  the path flown (measured until arrival, so up to goal_radius short of the
//                  goal: p can be below l, and SPL is then 1)
//   extra distance p - l over the successful UAVs, mean and std; >= -goal_radius
//   average speed  per episode, the mean of p / flight time over its UAVs (all of them, each
//                  until its episode ended); then mean and std of that over the episodes
// Standard deviations are population ones (divide by the count). Pure; thread-safe.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "common/metrics/episode_outcome.h"

namespace cfsnav::actor::env {

using metrics::IsCollision;
using metrics::kOutcomes;
using metrics::Outcome;
using metrics::OutcomeName;
using metrics::ParseOutcome;

struct UavEpisode {
  int episode = 0;  // which episode of the scenario (groups the average speed)
  Outcome outcome = Outcome::kRunning;
  double path_length = 0;    // metres flown
  double straight_line = 0;  // start to goal, metres
  double flight_time = 0;    // seconds until arrival, failure or the step limit

  bool success() const { return outcome == Outcome::kArrived; }
  double Spl() const;
  double ExtraDistance() const { return path_length - straight_line; }
  double AverageSpeed() const { return flight_time > 0 ? path_length / flight_time : 0.0; }
};

struct MetricsSummary {
  int uavs = 0, episodes = 0;
  double success_rate = 0;  // fractions
  double collision_rate = 0;
  std::array<double, kOutcomes> outcome_rate{};  // indexed by Outcome
  double spl = 0;
  double extra_distance_mean = 0, extra_distance_std = 0;
  double speed_mean = 0, speed_std = 0;

  double rate(Outcome o) const { return outcome_rate[static_cast<int>(o)]; }
};

MetricsSummary Summarise(const std::vector<UavEpisode>& uav_episodes);

// The summary's mean extra distance, NaN when no UAV arrived (it is over the arrived; the
// summary's 0 then stands for none, and a mean over runs must leave it out).
double ExtraDistanceOfArrived(const MetricsSummary& m);

}  // namespace cfsnav::actor::env
