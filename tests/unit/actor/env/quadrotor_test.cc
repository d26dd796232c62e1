#include "actor/env/quadrotor.h"

#include <cmath>

#include <gtest/gtest.h>

#include "actor/env/bullet_world.h"

namespace cfsnav::actor::env {
namespace {

TEST(QuadrotorTest, PartsAreAHubFourArmsAndFourRotorsInsideTheBody) {
  const Primitive body = Quadrotor({1, 2, 3}, 0.5, 0.7, PrimitiveRole::kObstacle);
  EXPECT_DOUBLE_EQ(body.size.z(), 0.15);
  const Geometry parts = QuadrotorParts(body);
  ASSERT_EQ(parts.size(), 9u);
  int boxes = 0, rotors = 0;
  for (const Primitive& p : parts) {
    boxes += p.kind == PrimitiveKind::kBox;
    rotors += p.kind == PrimitiveKind::kCylinder;
    // Inside the body's bounding cylinder (radius span / 2) and its height.
    EXPECT_LE(std::hypot(p.center.x() - 1, p.center.y() - 2) + p.FootprintRadius(), 0.25 + 1e-9);
    EXPECT_LE(std::abs(p.center.z() - 3) + 0.5 * p.size.z(), 0.075 + 1e-9);
  }
  EXPECT_EQ(boxes, 5);
  EXPECT_EQ(rotors, 4);
}

// Bullet's compound is the parts: a ray through the middle meets the hub, one along a diagonal
// a rotor, one between two arms nothing; yaw turns it.
TEST(QuadrotorTest, TheBulletBodyIsItsParts) {
  for (const double yaw : {0.0, 0.4}) {
    BulletWorld world({Quadrotor({0, 0, 2}, 0.5, yaw, PrimitiveRole::kObstacle)}, 0, 0.25);
    const auto depth_from_above = [&](double r, double bearing) {
      const double x = r * std::cos(bearing + yaw), y = r * std::sin(bearing + yaw);
      return 10.0 * world.CastRay({x, y, 12}, {x, y, 2}, -1).fraction;
    };
    EXPECT_NEAR(depth_from_above(0.0, 0.0), 10.0 - 0.03, 5e-3);         // the hub's top: 0.2 x 0.15 up
    EXPECT_NEAR(depth_from_above(0.15, M_PI / 4), 10.0 - 0.075, 5e-3);  // a rotor's top
    EXPECT_EQ(world
                  .CastRay({0.2 * std::cos(yaw), 0.2 * std::sin(yaw), 12},
                           {0.2 * std::cos(yaw), 0.2 * std::sin(yaw), 1.9}, -1)
                  .fraction,
              1.0);  // between two arms, inside no rotor
  }
}

}  // namespace
}  // namespace cfsnav::actor::env
