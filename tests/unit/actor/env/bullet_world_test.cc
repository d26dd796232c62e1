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
    world->SetUavPosition(0, from);
    for (const Contact& c : world->DetectContacts()) {
      if (c.uav == 0) return c;
    }
  }
  return std::nullopt;
}

TEST(BulletWorldTest, TwoUavsFlownHeadOnCollide) {
  BulletWorld world({}, 2, 0.25);
  world.SetUavPosition(1, {0, 0, 2});
  std::optional<Contact> hit;
  for (double x = -3; x < 0 && !hit; x += 0.01) {
    world.SetUavPosition(0, {x, 0, 2});
    world.SetUavPosition(1, {-x, 0, 2});
    const auto contacts = world.DetectContacts();
    if (!contacts.empty()) {
      hit = contacts.front();
      EXPECT_NEAR(2 * -x, 0.5, 0.03);  // centres one diameter apart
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

TEST(BulletWorldTest, GroundAndBoundaryContactsAreTold) {
  const ArenaSize arena;
  Geometry statics = {Ground(arena)};
  const Geometry boundary = ArenaBoundary(arena);
  statics.insert(statics.end(), boundary.begin(), boundary.end());
  BulletWorld world(statics, 1, 0.25);
  auto down = FlyUntilContact(&world, {0, 0, 2}, {0, 0, -1});
  ASSERT_TRUE(down.has_value());
  EXPECT_EQ(down->kind, ContactKind::kGround);
  auto up = FlyUntilContact(&world, {0, 0, 2}, {0, 0, 6});
  ASSERT_TRUE(up.has_value());
  EXPECT_EQ(up->kind, ContactKind::kBoundary);  // the ceiling
  auto out = FlyUntilContact(&world, {0, 0, 2}, {12, 0, 2});
  ASSERT_TRUE(out.has_value());
  EXPECT_EQ(out->kind, ContactKind::kBoundary);  // leaving the arena
}

TEST(BulletWorldTest, FrozenUavsStillStopOthersButNotEachOther) {
  BulletWorld world({}, 3, 0.25);
  world.SetUavPosition(0, {0, 0, 2});
  world.SetUavPosition(1, {0.3, 0, 2});  // touching 0
  world.SetUavPosition(2, {10, 0, 2});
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

TEST(BulletWorldTest, RaysSeeSolidsAndOtherUavsButNotBoundariesOrThemselves) {
  Primitive wall{PrimitiveKind::kBox, PrimitiveRole::kSolid, {5, 0, 2}, {1, 10, 4}, 0};
  Primitive invisible{PrimitiveKind::kBox, PrimitiveRole::kBoundary, {2, 0, 2}, {0.5, 10, 4}, 0};
  BulletWorld world({wall, invisible}, 2, 0.25);
  world.SetUavPosition(0, {0, 0, 2});
  world.SetUavPosition(1, {0, 5, 2});
  EXPECT_NEAR(world.RayFraction({0, 0, 2}, {10, 0, 2}, 0) * 10, 4.5, 1e-3);   // wall face, through the boundary
  EXPECT_NEAR(world.RayFraction({0, 0, 2}, {0, 10, 2}, 0) * 10, 4.75, 1e-3);  // UAV 1's sphere
  EXPECT_EQ(world.RayFraction({0, 0, 2}, {0, -10, 2}, 0), 1.0);               // nothing; own sphere ignored
}

}  // namespace
}  // namespace cfsnav::actor::env
