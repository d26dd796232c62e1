// What an action means: the UAV's command limits (config.proto, UavConfig) and the map from a
// policy's action in [-1, 1]^3 to the body-frame command it stands for (x forward, y left, z up):
//   [forward m/s, climb m/s, yaw rate rad/s]       uav.action_mode YAW_RATE (yaw positive left)
//   [forward m/s, climb m/s, lateral m/s, + left]  uav.action_mode LATERAL
// The simulator (actor/env/uav_dynamics.h) flies these commands; the exported policy and the
// standalone policy library (flight/) emit them. Pure functions and value types; thread-safe.
#pragma once

#include <Eigen/Core>

#include "config.pb.h"

namespace cfsnav::obs {

struct UavLimits {
  double min_forward = 0, max_forward = 1.5, max_climb = 0.5, max_yaw_rate = 0.5;  // m/s, rad/s
  double time_constant = 0.1;                                                      // s
  bool lateral = false;      // action_mode LATERAL: the third command is a lateral speed
  double max_lateral = 0.5;  // m/s
  static UavLimits FromConfig(const config::UavConfig& uav);
};

// The command of an action in [-1, 1]^3 (clamped). Per component it is action * scale + offset
// (CommandScale, CommandOffset: the same map as one multiply-add, for the exported graph).
Eigen::Vector3d CommandFromAction(const UavLimits& limits, const Eigen::Vector3d& action);
Eigen::Vector3d CommandScale(const UavLimits& limits);
Eigen::Vector3d CommandOffset(const UavLimits& limits);

}  // namespace cfsnav::obs
