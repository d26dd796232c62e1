#include "actor/env/scene_stats.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "actor/env/hazard_depth.h"

namespace cfsnav::actor::env {

double SceneStats::Quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0.0;
  const double at = q * static_cast<double>(sorted.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(at)), hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (at - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

std::string SceneStats::Header() {
  return "scene           poses  near above horizon  lines within 2 m  d_min p10 / p50 / p90 (< d_safe)   "
         "whole-image min p50 (< d_safe)";
}

std::string SceneStats::Row(const std::string& scene) const {
  const auto below = [&](const std::vector<double>& v) {
    return static_cast<double>(std::count_if(v.begin(), v.end(), [&](double d) { return d < safe_distance; })) /
           static_cast<double>(std::max<std::size_t>(v.size(), 1));
  };
  char line[256];
  std::snprintf(line, sizeof(line), "%-15s %5d  %18.3f  %16.3f  %5.2f / %5.2f / %5.2f (%4.2f)  %17.2f (%4.2f)",
                scene.c_str(), poses, near_above_horizon, lines_near_scenery, Quantile(hazard_depth, 0.1),
                Quantile(hazard_depth, 0.5), Quantile(hazard_depth, 0.9), below(hazard_depth),
                Quantile(whole_image_depth, 0.5), below(whole_image_depth));
  return line;
}

Expected<SceneStats> MeasureScene(const config::Config& config, int poses, const CameraFactory& cameras) {
  config::Config one = config;
  one.mutable_env()->set_num_uavs(1);
  one.mutable_env()->clear_obstacles();
  CFSNAV_ASSIGN_OR_RETURN(auto env, SwarmEnv::Create(one, one.seed(), cameras));
  const SwarmSpec& spec = env->spec();
  const obs::CameraModel& camera = spec.camera;
  const HazardDepth hazards(camera, config::RewardConfig::HAZARDS);
  SceneStats s;
  s.safe_distance = one.reward().safe_distance();
  long above = 0, near = 0;
  int lines_near = 0;
  for (int k = 0; k < poses; ++k) {
    CFSNAV_RETURN_IF_ERROR(env->Reset(one.seed() + static_cast<uint64_t>(k)));
    const std::vector<float>& depth = env->metric_depth();
    for (int v = 0; v < camera.height; ++v) {
      for (int u = 0; u < camera.width; ++u) {
        if (camera.PixelDirection(u, v).z() <= 0) continue;
        ++above;
        near += depth[static_cast<std::size_t>(v) * camera.width + u] < SceneStats::kNearDepth;
      }
    }
    const UavState& uav = env->uavs()[0];
    s.hazard_depth.push_back(hazards.Nearest(uav.position, uav.yaw, depth, *spec.terrain, spec.uav_radius));
    s.whole_image_depth.push_back(*std::min_element(depth.begin(), depth.end()));
    const Eigen::Vector3d a = env->starts()[0], b = env->goals()[0];
    bool line_near = false;
    for (int t = 0; t <= 100 && !line_near; ++t) {
      const Eigen::Vector3d p = a + (b - a) * (t / 100.0);
      for (const Primitive& q : spec.scenery) line_near = line_near || q.ClearanceTo(p) < SceneStats::kLineReach;
    }
    lines_near += line_near;
  }
  s.poses = poses;
  s.near_above_horizon = above > 0 ? static_cast<double>(near) / static_cast<double>(above) : 0.0;
  s.lines_near_scenery = poses > 0 ? static_cast<double>(lines_near) / poses : 0.0;
  std::sort(s.hazard_depth.begin(), s.hazard_depth.end());
  std::sort(s.whole_image_depth.begin(), s.whole_image_depth.end());
  return s;
}

}  // namespace cfsnav::actor::env
