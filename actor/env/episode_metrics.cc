#include "actor/env/episode_metrics.h"

#include <algorithm>
#include <cmath>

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
  if (!success) return 0.0;
  return straight_line / std::max({path_length, straight_line, 1e-12});
}

MetricsSummary Summarise(const std::vector<UavEpisode>& episodes) {
  MetricsSummary s;
  s.uavs = static_cast<int>(episodes.size());
  if (episodes.empty()) return s;
  std::vector<double> extra, speed;
  for (const UavEpisode& e : episodes) {
    s.success_rate += e.success;
    s.collision_rate += e.collided;
    s.spl += e.Spl();
    if (e.success) {
      extra.push_back(e.ExtraDistance());
      speed.push_back(e.AverageSpeed());
    }
  }
  s.success_rate /= s.uavs;
  s.collision_rate /= s.uavs;
  s.spl /= s.uavs;
  MeanStd(extra, &s.extra_distance_mean, &s.extra_distance_std);
  MeanStd(speed, &s.speed_mean, &s.speed_std);
  return s;
}

}  // namespace cfsnav::actor::env
