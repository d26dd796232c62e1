#include "actor/env/scene_stats.h"

#include <gtest/gtest.h>

#include "actor/env/render/cameras_for_config.h"
#include "actor/env/scenario.h"

namespace cfsnav::actor::env {
namespace {

SceneStats Measure(const std::string& scene) {
  config::Config c;
  c.mutable_camera()->set_width(64);
  c.mutable_camera()->set_height(64);
  EXPECT_TRUE(ApplyScenario(scene, &c).ok());
  auto s = MeasureScene(c, 60, render::CamerasForConfig(c));
  EXPECT_TRUE(s.ok()) << s.status().message();
  return s.ok() ? *s : SceneStats{};
}

// The test scenes put scenery in front of the UAVs (issue targets over 60 poses, with the
// margins the 200-pose figures of docs/journal/worlds.md leave); the playground puts nothing, and
// there the safety term sees nothing either, while the whole image always sees the ground.
TEST(SceneStatsTest, TestScenesPutSceneryInViewThePlaygroundNothing) {
  const SceneStats playground = Measure("playground");
  EXPECT_EQ(playground.poses, 60);
  EXPECT_EQ(playground.near_above_horizon, 0.0);
  EXPECT_EQ(playground.lines_near_scenery, 0.0);
  EXPECT_EQ(SceneStats::Quantile(playground.hazard_depth, 0.0), 20.0);
  EXPECT_LT(SceneStats::Quantile(playground.whole_image_depth, 1.0), 5.0);  // the ground, inside d_safe
  EXPECT_GE(Measure("forest").near_above_horizon, 0.15);
  EXPECT_GE(Measure("snow_mountain").near_above_horizon, 0.12);
  EXPECT_GE(Measure("grassland").near_above_horizon, 0.035);
  const SceneStats forest = Measure("forest");
  EXPECT_GT(forest.lines_near_scenery, 0.2);
  EXPECT_LT(SceneStats::Quantile(forest.hazard_depth, 0.5), 8.0);
}

TEST(SceneStatsTest, QuantilesInterpolate) {
  const std::vector<double> v = {1, 2, 3, 5};
  EXPECT_DOUBLE_EQ(SceneStats::Quantile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(SceneStats::Quantile(v, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(SceneStats::Quantile(v, 1.0), 5.0);
  EXPECT_DOUBLE_EQ(SceneStats::Quantile({}, 0.5), 0.0);
}

}  // namespace
}  // namespace cfsnav::actor::env
