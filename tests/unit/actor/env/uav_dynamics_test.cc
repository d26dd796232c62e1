#include "actor/env/uav_dynamics.h"

#include <cmath>

#include <gtest/gtest.h>

namespace cfsnav::actor::env {
namespace {

TEST(UavDynamicsTest, VelocityFollowsTheCommandWithTheTimeConstant) {
  const obs::UavLimits l{0.0, 1.5, 0.5, 0.5, 0.1};
  UavState s;
  const Eigen::Vector3d cmd(1.0, 0.0, 0.0);
  for (int i = 0; i < 10; ++i) StepUav(l, cmd, 0.01, &s);  // one time constant
  EXPECT_NEAR(s.velocity.x(), 1.0 - std::exp(-1.0), 1e-9);
  for (int i = 0; i < 200; ++i) StepUav(l, cmd, 0.01, &s);
  EXPECT_NEAR(s.velocity.x(), 1.0, 1e-6);
}

TEST(UavDynamicsTest, FliesAlongItsHeadingAndClimbs) {
  const obs::UavLimits l{0.0, 1.5, 0.5, 0.5, 1e-6};  // instant response
  UavState s;
  s.yaw = M_PI / 2;  // facing +y
  for (int i = 0; i < 100; ++i) StepUav(l, {1.0, 0.2, 0.0}, 0.01, &s);
  EXPECT_NEAR(s.position.x(), 0.0, 1e-9);
  EXPECT_NEAR(s.position.y(), 1.0, 1e-6);
  EXPECT_NEAR(s.position.z(), 0.2, 1e-6);
}

// LATERAL: the third command is a sideways speed, and the heading turns toward the velocity
// (AirSim's ForwardOnly drivetrain) at up to max_yaw_rate.
TEST(UavDynamicsTest, LateralModeMovesSidewaysAndTurnsTowardTheVelocity) {
  obs::UavLimits l{0.0, 1.5, 0.5, 0.5, 1e-6};
  l.lateral = true;
  l.max_lateral = 0.8;
  // Pure sideways flight from yaw 0: moves toward +y (left) at once, and turns left, at the
  // rate limit, because the velocity's bearing is 90 degrees off the heading.
  UavState s;
  StepUav(l, {0.0, 0.0, 0.5}, 0.01, &s);
  EXPECT_NEAR(s.position.y(), 0.005, 1e-9);
  EXPECT_NEAR(s.position.x(), 0.0, 1e-12);
  EXPECT_NEAR(s.yaw, 0.005, 1e-9);  // 0.5 rad/s for 0.01 s
  // Straight ahead: no turn.
  UavState ahead;
  for (int i = 0; i < 50; ++i) StepUav(l, {1.0, 0.0, 0.0}, 0.01, &ahead);
  EXPECT_DOUBLE_EQ(ahead.yaw, 0.0);
  EXPECT_NEAR(ahead.position.x(), 0.5, 1e-6);
  // Flying forward and sideways, the heading converges on the velocity's direction, where
  // the sideways speed turns into the forward motion of a turning UAV.
  UavState turning;
  for (int i = 0; i < 2000; ++i) StepUav(l, {1.0, 0.0, 0.3}, 0.01, &turning);
  EXPECT_NE(turning.yaw, 0.0);
  EXPECT_TRUE(turning.position.allFinite());
}

TEST(UavDynamicsTest, GoalIsExpressedInTheBodyFrame) {
  UavState s;
  s.position = {1, 1, 1};
  s.yaw = M_PI / 2;
  const Eigen::Vector3d g = GoalInBodyFrame(s, {1, 3, 2});  // 2 m ahead, 1 m up
  EXPECT_NEAR(g.x(), 2.0, 1e-12);
  EXPECT_NEAR(g.y(), 0.0, 1e-12);
  EXPECT_NEAR(g.z(), 1.0, 1e-12);
  EXPECT_NEAR(GoalInBodyFrame(s, {0, 1, 1}).y(), 1.0, 1e-12);  // -x is to the left when facing +y
}

}  // namespace
}  // namespace cfsnav::actor::env
