#include "actor/env/hazard_depth.h"

#include <algorithm>
#include <cmath>

namespace cfsnav::actor::env {

HazardDepth::HazardDepth(const obs::CameraModel& camera, config::RewardConfig::SafetyDepth mode)
    : camera_(camera), mode_(mode) {
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) directions_.push_back(camera.PixelDirection(u, v));
  }
}

double HazardDepth::Nearest(const Eigen::Vector3d& position, double yaw, std::span<const float> depth,
                            const Terrain& terrain, double uav_radius) const {
  if (mode_ == config::RewardConfig::WHOLE_IMAGE) return *std::min_element(depth.begin(), depth.end());
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double underside = position.z() - uav_radius;
  double nearest = camera_.max_range;
  for (std::size_t p = 0; p < depth.size(); ++p) {
    const double d = depth[p];
    if (d >= nearest) continue;
    const Eigen::Vector3d& dir = directions_[p];
    // Rays at or above the horizon never meet the ground below the flight level.
    if (dir.z() < 0) {
      const double x = position.x() + d * (c * dir.x() - s * dir.y());
      const double y = position.y() + d * (s * dir.x() + c * dir.y());
      const double z = position.z() + d * dir.z();
      const double ground = terrain.HeightAt(x, y);
      // On the ground (within what the depth's float precision and the slab's 1 cm allow)
      // and below the UAV's underside: flown over, not flown into.
      const bool on_ground = z <= ground + 0.02 + 0.002 * d;
      if (on_ground && ground < underside) continue;
    }
    nearest = d;
  }
  return nearest;
}

}  // namespace cfsnav::actor::env
