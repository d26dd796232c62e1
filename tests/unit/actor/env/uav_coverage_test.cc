#include "actor/env/uav_coverage.h"

#include <gtest/gtest.h>

#include "actor/env/render/cameras_for_config.h"

namespace cfsnav::actor::env {
namespace {

config::Config Camera(int pixels, int samples) {
  config::Config c;
  c.mutable_camera()->set_width(pixels);
  c.mutable_camera()->set_height(pixels);
  c.mutable_camera()->set_samples_per_pixel(samples);
  return c;
}

const std::vector<double> kDistances = {2, 4, 6, 8, 10};

// One ray at each pixel's centre misses a UAV under a pixel tall at some heights: at 48 px it
// flickers in and out from 6 m on. The nearest of 4 x 4 rays per pixel sees it at every height,
// at every distance, in the ray-cast reference and the EGL renderer alike, and covers about
// the pinhole's projected area (the body is a hub, arms and discs, not a box: less).
TEST(UavCoverageTest, OneRayPerPixelFlickersAreaSamplingSeesTheUavAtEveryHeight) {
  const auto centre = MeasureUavCoverage(Camera(48, 1), kDistances, 16, nullptr);
  ASSERT_TRUE(centre.ok()) << centre.status().message();
  EXPECT_EQ((*centre)[0].seen_fraction, 1.0);  // 2 m: 1.8 px tall
  double worst = 1;
  for (const UavCoverage& c : *centre) {
    if (c.distance >= 6) worst = std::min(worst, c.seen_fraction);
  }
  EXPECT_LT(worst, 1.0);
  for (const auto& factory : {CameraFactory(nullptr), render::CamerasForConfig(Camera(48, 4))}) {
    const auto area = MeasureUavCoverage(Camera(48, 4), kDistances, 16, factory);
    ASSERT_TRUE(area.ok()) << area.status().message();
    for (const UavCoverage& c : *area) {
      EXPECT_EQ(c.seen_fraction, 1.0) << c.distance << " m";
      EXPECT_GE(c.min_pixels, 1) << c.distance << " m";
      // At most the projected box's pixels, plus a pixel's border round it.
      EXPECT_LE(c.mean_pixels, (c.projected_span_px + 2) * (c.projected_height_px + 2)) << c.distance << " m";
    }
  }
}

TEST(UavCoverageTest, DistancesOutsideTheCameraRangeAreRefused) {
  const std::vector<double> bad = {25.0};
  EXPECT_EQ(MeasureUavCoverage(Camera(48, 1), bad, 4, nullptr).status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace cfsnav::actor::env
