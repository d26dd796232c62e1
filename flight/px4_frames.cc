#include "flight/px4_frames.h"

#include <cmath>

namespace cfsnav::flight {

VelocitySetpoint BodyFrdSetpoint(const double command[3], bool lateral) {
  VelocitySetpoint s;
  s.vx = command[0];
  s.vz = -command[1];
  if (lateral) {
    s.vy = -command[2];
  } else {
    s.yawspeed = -command[2];
  }
  return s;
}

VelocitySetpoint LocalNedSetpoint(const double command[3], bool lateral, double yaw_ned) {
  VelocitySetpoint s = BodyFrdSetpoint(command, lateral);
  const double c = std::cos(yaw_ned), sn = std::sin(yaw_ned);
  const double north = c * s.vx - sn * s.vy, east = sn * s.vx + c * s.vy;
  s.vx = north;
  s.vy = east;
  return s;
}

}  // namespace cfsnav::flight
