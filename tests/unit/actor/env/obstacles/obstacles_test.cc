#include "actor/env/obstacles/obstacles.h"

#include <algorithm>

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
  const std::vector<Eigen::Vector3d> starts = {{0, 0, 2}, {4, 4, 1}}, goals = {{-5, 3, 3}, {6, -6, 2}};
  std::vector<Eigen::Vector3d> keep = starts;
  keep.insert(keep.end(), goals.begin(), goals.end());
  std::mt19937_64 rng(3);
  const auto placed = PlaceObstacles(env, arena, Terrain(), 0.25, starts, goals, &rng);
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
  const auto pa = PlaceObstacles(env, {}, Terrain(), 0.25, {}, {}, &a),
             pb = PlaceObstacles(env, {}, Terrain(), 0.25, {}, {}, &b);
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
  const auto placed = PlaceObstacles(env, {}, Terrain(), 0.25, {}, {}, &rng);
  ASSERT_FALSE(placed.ok());
  EXPECT_NE(placed.status().message().find("env.obstacles[0]: cannot place obstacle"), std::string::npos)
      << placed.status().message();
}

// On-path placement: every obstacle's centre within 1 m (horizontally) of some UAV's
// start-goal line, between a quarter and three quarters along it, and clear of every start and
// goal; floating ones at the line's height.
TEST(ObstaclesTest, OnPathObstaclesLieOnAStartGoalLineAndClearOfEveryEnd) {
  config::EnvConfig env = WithObstacles(2);
  for (auto& o : *env.mutable_obstacles()) {
    o.set_placement(config::ObstacleSpec::ON_PATH);
    o.set_min_size(1.0);
    o.set_max_size(2.0);
  }
  const std::vector<Eigen::Vector3d> starts = {{-6, -6, 1.5}, {6, -6, 2.5}}, goals = {{6, 6, 1.5}, {-6, 6, 2.5}};
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    std::mt19937_64 rng(seed);
    const auto placed = PlaceObstacles(env, {}, Terrain(), 0.25, starts, goals, &rng);
    ASSERT_TRUE(placed.ok()) << placed.status().message();
    ASSERT_EQ(placed->size(), 8u);
    for (const Primitive& p : *placed) {
      double nearest = 1e9;
      for (std::size_t i = 0; i < starts.size(); ++i) {
        const Eigen::Vector2d a = starts[i].head<2>(), d = goals[i].head<2>() - a;
        const double t = std::clamp((p.center.head<2>() - a).dot(d) / d.squaredNorm(), 0.25, 0.75);
        nearest = std::min(nearest, (p.center.head<2>() - (a + t * d)).norm());
      }
      EXPECT_LE(nearest, 1.0 + 1e-9);
      for (const auto* ends : {&starts, &goals}) {
        for (const auto& q : *ends) EXPECT_GE(p.ClearanceTo(q), env.obstacle_clearance() + 0.25);
      }
      EXPECT_GE(p.size.x(), 1.0);
      EXPECT_LE(p.size.x(), 2.0);
    }
  }
}

// On terrain, obstacles stand on the ground under them.
TEST(ObstaclesTest, ObstaclesStandOnTheTerrain) {
  std::vector<float> heights;
  for (int j = 0; j <= 20; ++j) {
    for (int i = 0; i <= 20; ++i) heights.push_back(static_cast<float>(0.5 + 0.05 * i));
  }
  const Terrain terrain(-10, -10, 1.0, 20, 20, heights);
  config::EnvConfig env = WithObstacles(0);
  env.mutable_obstacles(3)->set_count(5);  // cylinders
  std::mt19937_64 rng(4);
  const auto placed = PlaceObstacles(env, {}, terrain, 0.25, {}, {}, &rng);
  ASSERT_TRUE(placed.ok());
  for (const Primitive& p : *placed) {
    const double base = p.center.z() - 0.5 * p.size.z();
    EXPECT_NEAR(base, terrain.LowestUnder(p.center.x(), p.center.y(), p.FootprintRadius()), 1e-9);
  }
}

}  // namespace
}  // namespace cfsnav::actor::env
