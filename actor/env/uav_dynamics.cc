#include "actor/env/uav_dynamics.h"

#include <algorithm>
#include <cmath>

namespace cfsnav::actor::env {

void StepUav(const obs::UavLimits& l, const Eigen::Vector3d& command, double dt, UavState* s) {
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
