#include "actor/env/hazard_depth.h"

#include <gtest/gtest.h>

#include "actor/env/bullet_world.h"
#include "actor/env/depth_cameras.h"
#include "actor/env/scenes/scene.h"

namespace cfsnav::actor::env {
namespace {

// One UAV at `position` facing +x in a world of `statics`, imaged by the Bullet ray-cast camera
// (the renderer's reference), then d_min in both modes.
struct DMin {
  double hazards, whole_image;
};

DMin Measure(const Geometry& statics, const Terrain& terrain, const Eigen::Vector3d& position) {
  obs::CameraModel m = obs::CameraModel::FromConfig(config::CameraConfig());
  m.width = m.height = 32;
  BulletWorld world(statics, 1, 0.25);
  world.SetUavPose(0, position, 0.0);
  RayCastCameras cams(&world, m);
  const std::vector<CameraPose> poses = {{position, 0.0, 0}};
  const std::vector<Eigen::Vector3d> positions = {position};
  const std::vector<char> visible = {1};
  std::vector<float> depth(32 * 32);
  EXPECT_TRUE(cams.Render({poses, positions, visible, 0.25}, depth).ok());
  return {HazardDepth(m, config::RewardConfig::HAZARDS).Nearest(position, 0.0, depth, terrain, 0.25),
          HazardDepth(m, config::RewardConfig::WHOLE_IMAGE).Nearest(position, 0.0, depth, terrain, 0.25)};
}

TEST(HazardDepthTest, GroundBelowTheFlightLevelIsLeftOutAndAnObstacleAheadCounts) {
  const ArenaSize arena;
  const Terrain flat;
  // Ground only: the whole image's minimum is the ground under the camera (2 m down, seen
  // 45 degrees down at the image's bottom edge: about 2 m), the hazard depth finds nothing.
  const DMin ground = Measure({Ground(arena)}, flat, {0, 0, 2});
  EXPECT_LT(ground.whole_image, 2.5);
  EXPECT_DOUBLE_EQ(ground.hazards, 20.0);
  // A box 3 m ahead: both see its face.
  const Primitive box{PrimitiveKind::kBox, PrimitiveRole::kObstacle, {3.5, 0, 2}, {1, 1, 1}, 0};
  const DMin obstacle = Measure({Ground(arena), box}, flat, {0, 0, 3.0});
  EXPECT_NEAR(obstacle.hazards, 3.0, 0.05);
  // Low down, the ground is nearer than the box in the whole image; the hazard is still the box.
  const DMin low = Measure({Ground(arena), box}, flat, {0, 0, 0.6});
  EXPECT_LT(low.whole_image, 1.0);
  EXPECT_NEAR(low.hazards, 3.0, 0.05);
}

TEST(HazardDepthTest, TerrainRisingToTheFlightLevelCounts) {
  // A ramp: flat up to x = 4, then rising 1 m per metre.
  std::vector<float> heights;
  for (int j = 0; j <= 20; ++j) {
    for (int i = 0; i <= 20; ++i) heights.push_back(static_cast<float>(std::max(0, i - 14)));
  }
  const auto ramp = std::make_shared<const Terrain>(-10.0, -10.0, 1.0, 20, 20, heights);
  const ArenaSize arena;
  const Geometry statics = {Ground(arena, 0.0), TerrainPrimitive(ramp)};
  // At 1 m, facing the ramp: it reaches the UAV's underside (0.75 m) at x = 4.75: counted.
  const DMin facing = Measure(statics, *ramp, {0, 0, 1.0});
  EXPECT_GT(facing.hazards, 4.0);
  EXPECT_LT(facing.hazards, 5.0);
  // Facing the ramp's foot from above it, flying higher than the slope's top in view: the
  // flat part below is left out, the slope rising above 3.75 m counts farther away.
  const DMin high = Measure(statics, *ramp, {0, 0, 4.0});
  EXPECT_GT(high.hazards, 7.0);
  EXPECT_LT(high.whole_image, high.hazards);
}

}  // namespace
}  // namespace cfsnav::actor::env
