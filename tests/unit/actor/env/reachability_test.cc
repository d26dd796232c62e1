#include "actor/env/reachability.h"

#include <gtest/gtest.h>

namespace cfsnav::actor::env {
namespace {

// A wall across the whole arena (floor to ceiling) cuts it in two; a gap in it joins the halves
// only when the gap leaves the UAV's radius plus the clearance on both sides.
TEST(ReachabilityTest, AWallCutsTheVolumeAndAGapJoinsItOnlyWhenWideEnough) {
  const ArenaSize arena;
  const Terrain flat;
  const Eigen::Vector3d a(-5, 0, 2), b(5, 0, 2);
  const auto wall = [](double y_lo, double y_hi) {
    return Primitive{
        PrimitiveKind::kBox, PrimitiveRole::kObstacle, {0, 0.5 * (y_lo + y_hi), 2}, {0.4, y_hi - y_lo, 4}, 0};
  };
  EXPECT_TRUE(ReachabilityGrid(arena, flat, {}, 0.25, 0.3).Connected(a, b));
  EXPECT_FALSE(ReachabilityGrid(arena, flat, {wall(-8, 8)}, 0.25, 0.3).Connected(a, b));
  // Walls whose bounding cylinders (radius half the box's diagonal) end at |y| = 1 and 3 around
  // a gap centred on y = 2: free width 2 m (wide) or, for the narrow gap, 0.8 m < 2 x 0.55.
  const Geometry wide = {wall(-8, -1.0), wall(5.0, 8)};
  EXPECT_TRUE(ReachabilityGrid(arena, flat, wide, 0.25, 0.3).Connected(a, b));
  const Geometry narrow = {wall(-8, 1.6), wall(2.4, 8)};
  EXPECT_FALSE(ReachabilityGrid(arena, flat, narrow, 0.25, 0.3).Connected(a, b));
}

TEST(ReachabilityTest, PointsTooNearASolidOrOutsideTheVolumeAreNotFree) {
  const ArenaSize arena;
  const Terrain flat;
  const Primitive post{PrimitiveKind::kCylinder, PrimitiveRole::kScenery, {0, 0, 2}, {0.4, 0.4, 4}, 0};
  const ReachabilityGrid grid(arena, flat, {post}, 0.25, 0.3);
  EXPECT_FALSE(grid.Free({0.5, 0, 2}));  // 0.3 m from its surface: within 0.25 + 0.3
  EXPECT_TRUE(grid.Free({1.5, 0, 2}));
  EXPECT_FALSE(grid.Free({7.95, 3, 2}));  // against a wall
  EXPECT_FALSE(grid.Free({3, 3, 3.9}));   // against the ceiling
  EXPECT_FALSE(grid.Free({3, 3, 9.0}));   // above it
  EXPECT_GT(grid.FreeFraction(), 0.5);
  EXPECT_LT(grid.FreeFraction(), 1.0);
}

// The grid follows the terrain: a point 2 m above a hill is inside, one below the hill's top
// is not.
TEST(ReachabilityTest, TheGridFollowsTheTerrain) {
  std::vector<float> heights(21 * 21, 1.5f);
  const Terrain raised(-10, -10, 1.0, 20, 20, heights);
  const ReachabilityGrid grid(ArenaSize{}, raised, {}, 0.25, 0.3);
  EXPECT_TRUE(grid.Free({0, 0, 3.5}));
  EXPECT_FALSE(grid.Free({0, 0, 1.0}));
  EXPECT_TRUE(grid.Connected({-5, 0, 2.0}, {5, 0, 5.0}));
}

}  // namespace
}  // namespace cfsnav::actor::env
