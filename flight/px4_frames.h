// cfsnav's command in the frames a PX4 flight stack takes velocity setpoints in. cfsnav's body
// frame is FLU (x forward, y left, z up) and its yaw rate is positive to the left
// (counter-clockwise seen from above); PX4 and MAVLink use FRD bodies (x forward, y right,
// z down) and a local NED frame (x north, y east, z down), yaw positive clockwise from north.
//   body FRD:  vx = forward, vy = -lateral, vz = -climb, yawspeed = -yaw rate
//              (MAV_FRAME_BODY_FRD; SET_POSITION_TARGET_LOCAL_NED with that frame)
//   local NED: the FRD velocity rotated by the UAV's heading yaw_ned; vz and yawspeed as in FRD
//              (MAV_FRAME_LOCAL_NED; PX4's TrajectorySetpoint velocity and yawspeed)
// In the YAW_RATE action mode the lateral speed is 0; in LATERAL the third command is the
// lateral speed and yawspeed is 0: the simulator turns the heading toward the velocity itself
// (uav_dynamics.h), a flight stack should be asked to do the same (for PX4, yaw NaN with
// MPC_YAW_MODE 3, "along trajectory"). Pure functions; thread-safe.
#pragma once

namespace cfsnav::flight {

struct VelocitySetpoint {
  double vx = 0, vy = 0, vz = 0;  // m/s in the setpoint's frame
  double yawspeed = 0;            // rad/s about the down axis (positive clockwise from above)
};

VelocitySetpoint BodyFrdSetpoint(const double command[3], bool lateral);
VelocitySetpoint LocalNedSetpoint(const double command[3], bool lateral, double yaw_ned);

}  // namespace cfsnav::flight
