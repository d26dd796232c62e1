#include "actor/env/uav_dynamics.h"

#include <algorithm>
#include <cmath>

namespace cfsnav::actor::env {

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

Eigen::Vector3d CommandFromAction(const UavLimits& l, const Eigen::Vector3d& action) {
  const Eigen::Vector3d a = action.cwiseMax(-1.0).cwiseMin(1.0);
  return {l.min_forward + 0.5 * (a.x() + 1.0) * (l.max_forward - l.min_forward), a.y() * l.max_climb,
          a.z() * (l.lateral ? l.max_lateral : l.max_yaw_rate)};
}

void StepUav(const UavLimits& l, const Eigen::Vector3d& command, double dt, UavState* s) {
  s->velocity += (command - s->velocity) * (1.0 - std::exp(-dt / l.time_constant));
  const double c = std::cos(s->yaw), sn = std::sin(s->yaw);
  const double forward = s->velocity.x(), climb = s->velocity.y();
  if (!l.lateral) {
    s->position += dt * Eigen::Vector3d(forward * c, forward * sn, climb);
    s->yaw = std::remainder(s->yaw + dt * s->velocity.z(), 2.0 * M_PI);
    return;
  }
  const double lateral = s->velocity.z();
  s->position += dt * Eigen::Vector3d(forward * c - lateral * sn, forward * sn + lateral * c, climb);
  const double bearing = (forward == 0 && lateral == 0) ? 0.0 : std::atan2(lateral, forward);
  const double yaw_rate = std::clamp(bearing / l.time_constant, -l.max_yaw_rate, l.max_yaw_rate);
  s->yaw = std::remainder(s->yaw + dt * yaw_rate, 2.0 * M_PI);
}

Eigen::Vector3d GoalInBodyFrame(const UavState& s, const Eigen::Vector3d& goal) {
  const Eigen::Vector3d d = goal - s.position;
  const double c = std::cos(s.yaw), sn = std::sin(s.yaw);
  return {c * d.x() + sn * d.y(), -sn * d.x() + c * d.y(), d.z()};
}

}  // namespace cfsnav::actor::env
