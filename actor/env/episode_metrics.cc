#include "actor/env/episode_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace cfsnav::actor::env {
namespace {

void MeanStd(const std::vector<double>& v, double* mean, double* stddev) {
  *mean = *stddev = 0;
  if (v.empty()) return;
  for (double x : v) *mean += x;
  *mean /= static_cast<double>(v.size());
  for (double x : v) *stddev += (x - *mean) * (x - *mean);
  *stddev = std::sqrt(*stddev / static_cast<double>(v.size()));
}

}  // namespace

double UavEpisode::Spl() const {
  if (!success()) return 0.0;
  return straight_line / std::max({path_length, straight_line, 1e-12});
}

MetricsSummary Summarise(const std::vector<UavEpisode>& uav_episodes) {
  MetricsSummary s;
  s.uavs = static_cast<int>(uav_episodes.size());
  if (uav_episodes.empty()) return s;
  std::vector<double> extra;
  std::map<int, std::pair<double, int>> episode_speed;  // episode -> (sum of speeds, UAVs)
  for (const UavEpisode& e : uav_episodes) {
    s.outcome_rate[static_cast<int>(e.outcome)] += 1;
    s.collision_rate += IsCollision(e.outcome);
    s.spl += e.Spl();
    if (e.success()) extra.push_back(e.ExtraDistance());
    auto& [sum, count] = episode_speed[e.episode];
    sum += e.AverageSpeed();
    ++count;
  }
  for (double& r : s.outcome_rate) r /= s.uavs;
  s.success_rate = s.rate(Outcome::kArrived);
  s.collision_rate /= s.uavs;
  s.spl /= s.uavs;
  s.episodes = static_cast<int>(episode_speed.size());
  std::vector<double> speed;
  for (const auto& [episode, sum_count] : episode_speed) speed.push_back(sum_count.first / sum_count.second);
  MeanStd(extra, &s.extra_distance_mean, &s.extra_distance_std);
  MeanStd(speed, &s.speed_mean, &s.speed_std);
  return s;
}

double ExtraDistanceOfArrived(const MetricsSummary& m) {
  return m.success_rate > 0 ? m.extra_distance_mean : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace cfsnav::actor::env
