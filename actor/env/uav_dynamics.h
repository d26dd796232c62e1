// The UAV model: body-frame commands followed through a first-order response, integrated per
// physics sub-step. The third action is the paper's "steering velocity in the y-axis", read one
// of two ways (uav.action_mode):
//   YAW_RATE  [forward speed, climb speed, yaw rate]: the UAV turns; it never moves sideways.
//   LATERAL   [forward speed, climb speed, lateral speed] in the body frame, the heading
//             following the horizontal velocity's direction (AirSim's ForwardOnly drivetrain):
//             it turns toward it at up to max_yaw_rate, with the velocity's time constant.
// The limits and the action's map to a command are the action's meaning (common/obs/action_command.h).
// Pure functions; thread-safe.
#pragma once

#include <Eigen/Core>

#include "common/obs/action_command.h"

namespace cfsnav::actor::env {

struct UavState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw = 0;
  // Body frame: [forward, climb, yaw rate] (YAW_RATE) or [forward, climb, lateral speed]
  // (LATERAL), in the units of the command; the observation's velocity.
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
};

// v += (command - v) (1 - exp(-dt / tau)), then position and yaw advance with the new v.
// LATERAL: the yaw rate is min(max_yaw_rate, |e| / tau) toward the horizontal velocity's
// bearing e in the body frame.
void StepUav(const obs::UavLimits& limits, const Eigen::Vector3d& command, double dt, UavState* state);

// goal - position, rotated into the body frame (x forward, y left, z up).
Eigen::Vector3d GoalInBodyFrame(const UavState& state, const Eigen::Vector3d& goal);

}  // namespace cfsnav::actor::env
