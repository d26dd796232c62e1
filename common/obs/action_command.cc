#include "common/obs/action_command.h"

namespace cfsnav::obs {

UavLimits UavLimits::FromConfig(const config::UavConfig& u) {
  UavLimits l;
  l.min_forward = u.min_forward_speed();
  l.max_forward = u.max_forward_speed();
  l.max_climb = u.max_climb_speed();
  l.max_yaw_rate = u.max_yaw_rate();
  l.max_lateral = u.max_lateral_speed();
  l.time_constant = u.velocity_time_constant_s();
  l.lateral = u.action_mode() == config::UavConfig::LATERAL;
  return l;
}

Eigen::Vector3d CommandScale(const UavLimits& l) {
  return {0.5 * (l.max_forward - l.min_forward), l.max_climb, l.lateral ? l.max_lateral : l.max_yaw_rate};
}

Eigen::Vector3d CommandOffset(const UavLimits& l) { return {0.5 * (l.max_forward + l.min_forward), 0.0, 0.0}; }

Eigen::Vector3d CommandFromAction(const UavLimits& l, const Eigen::Vector3d& action) {
  const Eigen::Vector3d a = action.cwiseMax(-1.0).cwiseMin(1.0);
  return {l.min_forward + 0.5 * (a.x() + 1.0) * (l.max_forward - l.min_forward), a.y() * l.max_climb,
          a.z() * (l.lateral ? l.max_lateral : l.max_yaw_rate)};
}

}  // namespace cfsnav::obs
