// Episode metrics of the paper (Performance Metrics), per UAV and aggregated:
//   success       reached the goal (within goal_radius) without collision within the step limit
//   SPL           S * l / max(p, l), l the straight-line start-goal distance, p the path flown
//   extra distance p - l, over successful UAVs
//   average speed p / flight time, over successful UAVs
// Aggregates are means over UAVs and episodes (SPL and success over all UAVs; extra distance
// and speed over the successful ones, with their standard deviations). Pure; thread-safe.
#pragma once

#include <vector>

namespace cfsnav::actor::env {

struct UavEpisode {
  bool success = false;
  bool collided = false;
  double path_length = 0;    // metres flown
  double straight_line = 0;  // start to goal, metres
  double flight_time = 0;    // seconds until arrival, collision or truncation

  double Spl() const;
  double ExtraDistance() const { return path_length - straight_line; }
  double AverageSpeed() const { return flight_time > 0 ? path_length / flight_time : 0.0; }
};

struct MetricsSummary {
  int uavs = 0;
  double success_rate = 0;  // fraction
  double collision_rate = 0;
  double spl = 0;
  double extra_distance_mean = 0, extra_distance_std = 0;
  double speed_mean = 0, speed_std = 0;
};

MetricsSummary Summarise(const std::vector<UavEpisode>& episodes);

}  // namespace cfsnav::actor::env
