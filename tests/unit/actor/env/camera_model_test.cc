#include "actor/env/camera_model.h"

#include <cmath>

#include <gtest/gtest.h>

namespace cfsnav::actor::env {
namespace {

TEST(CameraModelTest, PinholeGeometryFollowsTheFieldOfView) {
  CameraModel m;  // 84 x 84, 90 degrees
  EXPECT_NEAR(m.focal_px(), 42.0, 1e-9);
  EXPECT_NEAR(m.vertical_fov(), M_PI / 2, 1e-9);
  // The left edge of the image looks 45 degrees to the left (+y), through pixel centres.
  const Eigen::Vector3d left = m.PixelDirection(0, 41);
  EXPECT_NEAR(left.y(), (42.0 - 0.5) / 42.0, 1e-9);
  EXPECT_DOUBLE_EQ(left.x(), 1.0);
  EXPECT_GT(m.PixelDirection(41, 83).z() * -1, 0.9);  // bottom row looks down
}

TEST(CameraModelTest, NormalisationClipsToTheRange) {
  CameraModel m;
  EXPECT_FLOAT_EQ(m.Normalise(0.0), 0.0f);
  EXPECT_FLOAT_EQ(m.Normalise(0.2), 0.0f);
  EXPECT_FLOAT_EQ(m.Normalise(10.1), 0.5f);
  EXPECT_FLOAT_EQ(m.Normalise(100.0), 1.0f);
  EXPECT_NEAR(m.Metric(m.Normalise(7.3)), 7.3, 1e-5);
}

TEST(CameraModelTest, QuantisationRoundsToTheNearestLevel) {
  const std::vector<float> v = {0.0f, 0.5f, 1.0f, 1.2f, -0.1f, 0.001f};
  std::vector<uint8_t> q8(v.size());
  QuantiseDepth8(v, q8);
  EXPECT_EQ(q8, (std::vector<uint8_t>{0, 128, 255, 255, 0, 0}));
  std::vector<uint16_t> q16(v.size());
  QuantiseDepth(v, 16, q16);
  EXPECT_EQ(q16[1], 32768);
  EXPECT_EQ(q16[2], 65535);
  EXPECT_EQ(q16[5], 66);
}

}  // namespace
}  // namespace cfsnav::actor::env
