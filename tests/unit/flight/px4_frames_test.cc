// cfsnav's FLU command as PX4 velocity setpoints: signs flip for y, z and yaw in FRD, and the
// local NED velocity follows the heading.
#include "flight/px4_frames.h"

#include <cmath>

#include <gtest/gtest.h>

namespace cfsnav::flight {
namespace {

TEST(Px4FramesTest, BodyFrdFlipsClimbAndALeftTurn) {
  const double command[3] = {1.2, 0.4, 0.3};  // forward, climb, yaw left
  const VelocitySetpoint s = BodyFrdSetpoint(command, false);
  EXPECT_DOUBLE_EQ(s.vx, 1.2);
  EXPECT_DOUBLE_EQ(s.vy, 0.0);
  EXPECT_DOUBLE_EQ(s.vz, -0.4);        // up is -z in FRD
  EXPECT_DOUBLE_EQ(s.yawspeed, -0.3);  // left is counter-clockwise: negative about down
}

TEST(Px4FramesTest, TheLateralModesLeftSpeedIsNegativeY) {
  const double command[3] = {1.0, -0.2, 0.5};  // forward, descend, 0.5 m/s to the left
  const VelocitySetpoint s = BodyFrdSetpoint(command, true);
  EXPECT_DOUBLE_EQ(s.vy, -0.5);
  EXPECT_DOUBLE_EQ(s.vz, 0.2);
  EXPECT_DOUBLE_EQ(s.yawspeed, 0.0);
}

TEST(Px4FramesTest, LocalNedRotatesByTheHeading) {
  const double forward[3] = {1.0, 0.0, 0.0};
  VelocitySetpoint s = LocalNedSetpoint(forward, false, 0.0);  // facing north
  EXPECT_NEAR(s.vx, 1.0, 1e-12);
  EXPECT_NEAR(s.vy, 0.0, 1e-12);
  s = LocalNedSetpoint(forward, false, M_PI / 2);  // facing east
  EXPECT_NEAR(s.vx, 0.0, 1e-12);
  EXPECT_NEAR(s.vy, 1.0, 1e-12);
  const double left[3] = {0.0, 0.3, 0.5};  // lateral mode: 0.5 m/s left while facing east -> north
  s = LocalNedSetpoint(left, true, M_PI / 2);
  EXPECT_NEAR(s.vx, 0.5, 1e-12);
  EXPECT_NEAR(s.vy, 0.0, 1e-12);
  EXPECT_NEAR(s.vz, -0.3, 1e-12);
}

}  // namespace
}  // namespace cfsnav::flight
