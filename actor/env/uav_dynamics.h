// The UAV model: body-frame commands [forward speed, climb speed, yaw rate] followed through a
// first-order response, integrated per physics sub-step. Pure functions; thread-safe.
#pragma once

#include <Eigen/Core>

#include "config.pb.h"

namespace cfsnav::actor::env {

struct UavLimits {
  double min_forward = 0, max_forward = 1.5, max_climb = 0.5, max_yaw_rate = 0.5;  // m/s, rad/s
  double time_constant = 0.1;                                                      // s
  static UavLimits FromConfig(const config::UavConfig& uav);
};

struct UavState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw = 0;
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // [forward, climb, yaw rate], body frame
};

// An action in [-1, 1]^3 (clamped) to the command it stands for.
Eigen::Vector3d CommandFromAction(const UavLimits& limits, const Eigen::Vector3d& action);

// v += (command - v) (1 - exp(-dt / tau)), then position and yaw advance with the new v.
void StepUav(const UavLimits& limits, const Eigen::Vector3d& command, double dt, UavState* state);

// goal - position, rotated into the body frame (x forward, y left, z up).
Eigen::Vector3d GoalInBodyFrame(const UavState& state, const Eigen::Vector3d& goal);

}  // namespace cfsnav::actor::env
