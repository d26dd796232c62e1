#include "actor/env/depth_cameras.h"

#include <cmath>

#include <gtest/gtest.h>

#include "actor/env/bullet_world.h"

namespace cfsnav::actor::env {
namespace {

obs::CameraModel SmallCamera() {
  obs::CameraModel m = obs::CameraModel::FromConfig(config::CameraConfig());  // the config's defaults
  m.width = 32;
  m.height = 24;
  return m;
}

TEST(RayCastCamerasTest, AWallFacingTheCameraHasOneZDepthEverywhere) {
  // z-depth of a plane perpendicular to the optical axis is the same at every pixel.
  const Primitive wall{PrimitiveKind::kBox, PrimitiveRole::kObstacle, {6.5, 0, 2}, {1, 100, 100}, 0};
  BulletWorld world({wall}, 1, 0.25);
  world.SetUavPose(0, {0, 0, 2}, 0.0);
  RayCastCameras cams(&world, SmallCamera());
  const std::vector<CameraPose> poses = {{{0, 0, 2}, 0.0, 0}};
  const std::vector<Eigen::Vector3d> positions = {{0, 0, 2}};
  const std::vector<char> visible = {1};
  std::vector<float> depth(32 * 24);
  ASSERT_TRUE(cams.Render({poses, positions, visible, 0.25}, depth).ok());
  for (float d : depth) EXPECT_NEAR(d, 6.0f, 1e-3f);
}

TEST(RayCastCamerasTest, HeadingAndImageAxesFollowTheCameraModel) {
  // A thin post 5 m to the UAV's left (+y) when it faces +y... i.e. straight ahead, and the
  // ground below: the post fills the centre column, the ground the bottom rows, the sky is
  // max_range.
  const Primitive post{PrimitiveKind::kCylinder, PrimitiveRole::kObstacle, {0, 5, 2}, {0.6, 0.6, 1.0}, 0};
  const Primitive ground{PrimitiveKind::kBox, PrimitiveRole::kGround, {0, 0, -0.5}, {200, 200, 1}, 0};
  BulletWorld world({post, ground}, 1, 0.25);
  const obs::CameraModel m = SmallCamera();
  RayCastCameras cams(&world, m);
  const std::vector<CameraPose> poses = {{{0, 0, 2}, M_PI / 2, 0}};
  const std::vector<Eigen::Vector3d> positions = {{0, 0, 2}};
  const std::vector<char> visible = {1};
  std::vector<float> d(m.width * m.height);
  ASSERT_TRUE(cams.Render({poses, positions, visible, 0.25}, d).ok());
  const auto at = [&](int u, int v) { return d[v * m.width + u]; };
  EXPECT_NEAR(at(m.width / 2, m.height / 2), 4.7f, 0.05f);     // the post's near face
  EXPECT_FLOAT_EQ(at(1, 1), static_cast<float>(m.max_range));  // sky, top left
  // Bottom row: the ground, 2 m below, at z-depth 2 / tan(angle below the axis).
  const Eigen::Vector3d dir = m.PixelDirection(0, m.height - 1);
  EXPECT_NEAR(at(0, m.height - 1), 2.0 / -dir.z(), 0.01);
}

}  // namespace
}  // namespace cfsnav::actor::env
