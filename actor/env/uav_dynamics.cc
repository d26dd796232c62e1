#include "actor/env/uav_dynamics.h"

#include <algorithm>
#include <cmath>

namespace cfsnav::actor::env {

UavLimits UavLimits::FromConfig(const config::UavConfig& u) {
  return {u.min_forward_speed(), u.max_forward_speed(), u.max_climb_speed(), u.max_yaw_rate(),
          u.velocity_time_constant_s()};
}

Eigen::Vector3d CommandFromAction(const UavLimits& l, const Eigen::Vector3d& action) {
  const Eigen::Vector3d a = action.cwiseMax(-1.0).cwiseMin(1.0);
  return {l.min_forward + 0.5 * (a.x() + 1.0) * (l.max_forward - l.min_forward), a.y() * l.max_climb,
          a.z() * l.max_yaw_rate};
}

void StepUav(const UavLimits& l, const Eigen::Vector3d& command, double dt, UavState* s) {
  s->velocity += (command - s->velocity) * (1.0 - std::exp(-dt / l.time_constant));
  s->position +=
      dt * Eigen::Vector3d(s->velocity.x() * std::cos(s->yaw), s->velocity.x() * std::sin(s->yaw), s->velocity.y());
  s->yaw = std::remainder(s->yaw + dt * s->velocity.z(), 2.0 * M_PI);
}

Eigen::Vector3d GoalInBodyFrame(const UavState& s, const Eigen::Vector3d& goal) {
  const Eigen::Vector3d d = goal - s.position;
  const double c = std::cos(s.yaw), sn = std::sin(s.yaw);
  return {c * d.x() + sn * d.y(), -sn * d.x() + c * d.y(), d.z()};
}

}  // namespace cfsnav::actor::env
