#include "actor/env/obstacles/obstacles.h"

#include <gtest/gtest.h>

namespace cfsnav::actor::env {
namespace {

config::EnvConfig WithObstacles(int per_shape) {
  config::EnvConfig env;
  for (auto shape : {config::ObstacleSpec::CUBE, config::ObstacleSpec::SPHERE, config::ObstacleSpec::TRIANGLE,
                     config::ObstacleSpec::CYLINDER}) {
    auto* o = env.add_obstacles();
    o->set_shape(shape);
    o->set_count(per_shape);
  }
  return env;
}

TEST(ObstaclesTest, EveryObstacleIsInsideTheArenaAndClearOfStartsAndGoals) {
  const config::EnvConfig env = WithObstacles(3);
  const ArenaSize arena;
  const std::vector<Eigen::Vector3d> keep = {{0, 0, 2}, {4, 4, 1}, {-5, 3, 3}, {6, -6, 2}};
  std::mt19937_64 rng(3);
  const auto placed = PlaceObstacles(env, arena, 0.25, keep, &rng);
  ASSERT_TRUE(placed.ok()) << placed.status().message();
  ASSERT_EQ(placed->size(), 12u);
  for (const Primitive& p : *placed) {
    EXPECT_LE(std::abs(p.center.x()), 0.5 * arena.x);
    EXPECT_LE(std::abs(p.center.y()), 0.5 * arena.y);
    EXPECT_GE(p.center.z() - 0.5 * p.size.z(), -1e-9);           // not below the ground
    EXPECT_LE(p.center.z() + 0.5 * p.size.z(), arena.z + 1e-9);  // nor above the ceiling
    for (const auto& q : keep) EXPECT_GE(p.ClearanceTo(q), env.obstacle_clearance() + 0.25);
  }
}

TEST(ObstaclesTest, SameSeedSameObstacles) {
  const config::EnvConfig env = WithObstacles(2);
  std::mt19937_64 a(9), b(9);
  const auto pa = PlaceObstacles(env, {}, 0.25, {}, &a), pb = PlaceObstacles(env, {}, 0.25, {}, &b);
  ASSERT_TRUE(pa.ok() && pb.ok());
  for (std::size_t i = 0; i < pa->size(); ++i) EXPECT_EQ((*pa)[i].center, (*pb)[i].center);
}

TEST(ObstaclesTest, AnArenaThatCannotHoldThemIsAClearError) {
  config::EnvConfig env;
  auto* o = env.add_obstacles();
  o->set_shape(config::ObstacleSpec::CYLINDER);
  o->set_count(200);
  o->set_min_size(1.4);
  std::mt19937_64 rng(1);
  const auto placed = PlaceObstacles(env, {}, 0.25, {}, &rng);
  ASSERT_FALSE(placed.ok());
  EXPECT_NE(placed.status().message().find("env.obstacles[0]: cannot place obstacle"), std::string::npos)
      << placed.status().message();
}

}  // namespace
}  // namespace cfsnav::actor::env
