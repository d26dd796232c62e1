#include "common/obs/camera_model.h"

#include <cmath>

#include <gtest/gtest.h>

namespace cfsnav::obs {
namespace {

// The config's defaults: 84 x 84, 90 degrees, 0.2-20 m.
obs::CameraModel Default() { return obs::CameraModel::FromConfig(config::CameraConfig()); }

TEST(CameraModelTest, PinholeGeometryFollowsTheFieldOfView) {
  const obs::CameraModel m = Default();
  EXPECT_NEAR(m.focal_px(), 42.0, 1e-9);
  EXPECT_NEAR(m.vertical_fov(), M_PI / 2, 1e-9);
  // The left edge of the image looks 45 degrees to the left (+y), through pixel centres.
  const Eigen::Vector3d left = m.PixelDirection(0, 41);
  EXPECT_NEAR(left.y(), (42.0 - 0.5) / 42.0, 1e-9);
  EXPECT_DOUBLE_EQ(left.x(), 1.0);
  EXPECT_GT(m.PixelDirection(41, 83).z() * -1, 0.9);  // bottom row looks down
}

TEST(CameraModelTest, NormalisationClipsToTheRange) {
  const obs::CameraModel m = Default();
  EXPECT_FLOAT_EQ(m.Normalise(0.0), 0.0f);
  EXPECT_FLOAT_EQ(m.Normalise(0.2), 0.0f);
  EXPECT_FLOAT_EQ(m.Normalise(10.1), 0.5f);
  EXPECT_FLOAT_EQ(m.Normalise(100.0), 1.0f);
  EXPECT_NEAR(m.Metric(m.Normalise(7.3)), 7.3, 1e-5);
}

}  // namespace
}  // namespace cfsnav::obs
