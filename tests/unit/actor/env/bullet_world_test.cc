#include "actor/env/bullet_world.h"

#include <gtest/gtest.h>

#include "actor/env/scenes/scene.h"

namespace cfsnav::actor::env {
namespace {

// Flies UAV 0 from `from` toward `to` in 1 cm steps; returns the contact that stopped it.
std::optional<Contact> FlyUntilContact(BulletWorld* world, Eigen::Vector3d from, const Eigen::Vector3d& to) {
  const Eigen::Vector3d step = 0.01 * (to - from).normalized();
  const int steps = static_cast<int>((to - from).norm() / 0.01);
  for (int i = 0; i < steps; ++i, from += step) {
    world->SetUavPose(0, from, 0.0);
    for (const Contact& c : world->DetectContacts()) {
      if (c.uav == 0) return c;
    }
  }
  return std::nullopt;
}

TEST(BulletWorldTest, TwoUavsFlownHeadOnCollide) {
  BulletWorld world({}, 2, 0.25);
  world.SetUavPose(1, {0, 0, 2}, 0.0);
  std::optional<Contact> hit;
  for (double x = -3; x < 0 && !hit; x += 0.01) {
    world.SetUavPose(0, {x, 0, 2}, 0.0);
    world.SetUavPose(1, {-x, 0, 2}, 0.0);
    const auto contacts = world.DetectContacts();
    if (!contacts.empty()) {
      hit = contacts.front();
      // Centres 0.40 m apart: the rotor rims (0.3 + 0.19 of the 0.5 m span along the diagonals,
      // 0.2 m along x) meet.
      EXPECT_NEAR(2 * -x, 0.40, 0.03);
      EXPECT_EQ(contacts.size(), 2u);  // reported for both
    }
  }
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->kind, ContactKind::kUav);
}

class ObstacleCollisionTest : public ::testing::TestWithParam<PrimitiveKind> {};

std::string ShapeName(const ::testing::TestParamInfo<PrimitiveKind>& info) {
  constexpr const char* kNames[] = {"Box", "Sphere", "Cylinder", "TriangularPrism", "Cone"};
  return kNames[static_cast<int>(info.param)];
}

TEST_P(ObstacleCollisionTest, AUavFlownIntoEachShapeCollidesAtItsSurface) {
  Primitive p;
  p.kind = GetParam();
  p.center = {0, 0, 2};
  p.size = {1.0, 1.0, 4.0};
  if (p.kind == PrimitiveKind::kSphere) p.size = {1.0, 1.0, 1.0};
  BulletWorld world({p}, 1, 0.25);
  const auto hit = FlyUntilContact(&world, {-4, 0, 2}, {0, 0, 2});
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->kind, ContactKind::kObstacle);
}

INSTANTIATE_TEST_SUITE_P(Shapes, ObstacleCollisionTest,
                         ::testing::Values(PrimitiveKind::kBox, PrimitiveKind::kSphere, PrimitiveKind::kCylinder,
                                           PrimitiveKind::kTriangularPrism, PrimitiveKind::kCone),
                         ShapeName);

TEST(BulletWorldTest, GroundSceneryAndObstacleContactsAreToldApart) {
  const ArenaSize arena;
  const Geometry statics = {Ground(arena),
                            {PrimitiveKind::kCylinder, PrimitiveRole::kScenery, {4, 0, 2}, {0.4, 0.4, 4}, 0},
                            {PrimitiveKind::kBox, PrimitiveRole::kObstacle, {-4, 0, 2}, {1, 1, 1}, 0}};
  BulletWorld world(statics, 1, 0.25);
  auto down = FlyUntilContact(&world, {0, 0, 2}, {0, 0, -1});
  ASSERT_TRUE(down.has_value());
  EXPECT_EQ(down->kind, ContactKind::kGround);
  auto trunk = FlyUntilContact(&world, {0, 0, 2}, {6, 0, 2});
  ASSERT_TRUE(trunk.has_value());
  EXPECT_EQ(trunk->kind, ContactKind::kScenery);
  auto box = FlyUntilContact(&world, {0, 0, 2}, {-6, 0, 2});
  ASSERT_TRUE(box.has_value());
  EXPECT_EQ(box->kind, ContactKind::kObstacle);
}

// A height field's triangles collide where Terrain::HeightAt says the surface is, and rays
// stop there.
TEST(BulletWorldTest, TerrainCollidesAndIsSeenWhereItsHeightFieldSays) {
  std::vector<float> heights;
  for (int j = 0; j <= 10; ++j) {
    for (int i = 0; i <= 10; ++i) heights.push_back(static_cast<float>(0.3 * i + 0.1 * (j % 3)));  // a ramp, ridged
  }
  const auto terrain = std::make_shared<const Terrain>(-5.0, -5.0, 1.0, 10, 10, heights);
  const ArenaSize arena;
  BulletWorld world({Ground(arena, terrain->MinHeight()), TerrainPrimitive(terrain)}, 1, 0.25);
  for (const auto& [x, y] : {std::pair{-3.3, 1.2}, {0.4, -2.7}, {2.6, 3.9}}) {
    const double surface = terrain->HeightAt(x, y);
    EXPECT_NEAR(10.0 - world.CastRay({x, y, 10.0}, {x, y, 0.0}, -1).fraction * 10.0, surface, 1e-3) << x << ", " << y;
    auto down = FlyUntilContact(&world, {x, y, surface + 1.0}, {x, y, surface - 1.0});
    ASSERT_TRUE(down.has_value());
    EXPECT_EQ(down->kind, ContactKind::kGround);
  }
}

TEST(BulletWorldTest, FrozenUavsStillStopOthersButNotEachOther) {
  BulletWorld world({}, 3, 0.25);
  world.SetUavPose(0, {0, 0, 2}, 0.0);
  world.SetUavPose(1, {0.3, 0, 2}, 0.0);  // touching 0
  world.SetUavPose(2, {10, 0, 2}, 0.0);
  world.SetUavActive(0, false);
  world.SetUavActive(1, false);
  EXPECT_TRUE(world.DetectContacts().empty());
  world.SetUavActive(1, true);
  const auto contacts = world.DetectContacts();
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_EQ(contacts[0].uav, 1);
  world.SetUavEnabled(0, false);  // removed: no more contact
  EXPECT_TRUE(world.DetectContacts().empty());
}

TEST(BulletWorldTest, RaysSeeSolidsAndOtherUavsButNotThemselves) {
  Primitive wall{PrimitiveKind::kBox, PrimitiveRole::kObstacle, {5, 0, 2}, {1, 10, 4}, 0};
  BulletWorld world({wall}, 2, 0.25);
  world.SetUavPose(0, {0, 0, 2}, 0.0);
  world.SetUavPose(1, {0, 5, 2}, 0.0);
  EXPECT_NEAR(world.CastRay({0, 0, 2}, {10, 0, 2}, 0).fraction * 10, 4.5, 1e-3);   // the wall's face
  EXPECT_NEAR(world.CastRay({0, 0, 2}, {0, 10, 2}, 0).fraction * 10, 4.93, 5e-3);  // UAV 1's hub (0.14 m wide)
  EXPECT_EQ(world.CastRay({0, 0, 2}, {0, -10, 2}, 0).fraction, 1.0);               // nothing; own sphere ignored
}

TEST(BulletWorldTest, ARayNamesWhatItHit) {
  const Primitive ground{PrimitiveKind::kBox, PrimitiveRole::kGround, {0, 0, -0.5}, {40, 40, 1}, 0};
  const Primitive wall{PrimitiveKind::kBox, PrimitiveRole::kObstacle, {5, 0, 2}, {1, 10, 4}, 0};
  BulletWorld world({ground}, 2, 0.25);
  world.SetObstacles({wall});
  world.SetUavPose(0, {0, 0, 2}, 0.0);
  world.SetUavPose(1, {0, 5, 2}, 0.0);
  const RayHit on_wall = world.CastRay({0, 0, 2}, {10, 0, 2}, 0);
  EXPECT_EQ(on_wall.primitive, 1);  // after the background's one
  EXPECT_EQ(on_wall.uav, -1);
  const RayHit on_ground = world.CastRay({0, 0, 2}, {0, 0, -8}, 0);
  EXPECT_EQ(on_ground.primitive, 0);
  const RayHit on_uav = world.CastRay({0, 0, 2}, {0, 10, 2}, 0);
  EXPECT_EQ(on_uav.uav, 1);
  EXPECT_EQ(on_uav.part, 0);  // quadrotor.h's first part: the hub
  EXPECT_FALSE(world.CastRay({0, 0, 2}, {0, -10, 2}, 0).hit());
}

}  // namespace
}  // namespace cfsnav::actor::env
