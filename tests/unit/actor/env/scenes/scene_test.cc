#include "actor/env/scenes/scene.h"

#include <cmath>

#include <gtest/gtest.h>

namespace cfsnav::actor::env {
namespace {

class SceneTest : public ::testing::TestWithParam<config::EnvConfig::Scene> {};

// Scenery sits in the edge band (edge_near_m..edge_far_m beyond the walls), in the inner band
// (the outer band_width_m of the volume) or further out; never in the middle of the volume.
// Generation is seeded.
TEST_P(SceneTest, SceneryLiesInItsBandsAndIsSeeded) {
  const auto scene = MakeScene(GetParam());
  const ArenaSize arena;
  const config::SceneryConfig sc;
  const Geometry g = scene->Background(arena, sc, 4);
  ASSERT_FALSE(g.empty());
  EXPECT_EQ(g.front().role, PrimitiveRole::kGround);
  int edge = 0, inner = 0;
  for (const Primitive& p : g) {
    if (p.role != PrimitiveRole::kScenery) continue;
    const double out = OutsideWalls(arena, p.center.x(), p.center.y());
    EXPECT_GT(out, -sc.band_width_m() - 1e-9) << scene->name() << " at " << p.center.transpose();
    edge += out >= sc.edge_near_m() && out <= sc.edge_far_m();
    inner += out < 0;
  }
  const Geometry again = scene->Background(arena, sc, 4);
  ASSERT_EQ(again.size(), g.size());
  for (std::size_t i = 0; i < g.size(); ++i) EXPECT_EQ(again[i].center, g[i].center);
  if (GetParam() == config::EnvConfig::PLAYGROUND) {
    EXPECT_EQ(g.size(), 1u);  // flat ground, nothing else
    return;
  }
  // The edge band holds about one item per edge_spacing_m of its mid-line (2 (16 + 16 + 4 x 1.75) m).
  EXPECT_GE(edge, 40) << scene->name();
  if (GetParam() == config::EnvConfig::FOREST || GetParam() == config::EnvConfig::SNOW_MOUNTAIN) {
    EXPECT_GE(inner, 1) << scene->name();
  } else {
    EXPECT_EQ(inner, 0) << scene->name();
  }
}

INSTANTIATE_TEST_SUITE_P(AllScenes, SceneTest,
                         ::testing::Values(config::EnvConfig::PLAYGROUND, config::EnvConfig::GRASSLAND,
                                           config::EnvConfig::SNOW_MOUNTAIN, config::EnvConfig::FOREST),
                         [](const ::testing::TestParamInfo<config::EnvConfig::Scene>& info) {
                           return config::EnvConfig::Scene_Name(info.param);
                         });

// The grassland rolls within +-relief_m inside the volume; the snow mountain's slopes rise
// beyond the walls; both meet the slab at the terrain's border.
TEST(SceneTest, TerrainHasTheConfiguredReliefAndSlopes) {
  const ArenaSize arena;
  config::SceneryConfig sc;
  sc.set_relief_m(0.8f);
  const auto grass = TerrainOf(MakeScene(config::EnvConfig::GRASSLAND)->Background(arena, sc, 3));
  const auto snow = TerrainOf(MakeScene(config::EnvConfig::SNOW_MOUNTAIN)->Background(arena, sc, 3));
  ASSERT_FALSE(grass->flat());
  ASSERT_FALSE(snow->flat());
  double lo = 1e9, hi = -1e9;
  for (double x = -8; x <= 8; x += 0.5) {
    for (double y = -8; y <= 8; y += 0.5) {
      lo = std::min(lo, grass->HeightAt(x, y));
      hi = std::max(hi, grass->HeightAt(x, y));
      EXPECT_LE(std::abs(snow->HeightAt(x, y)), 0.4 * 0.8 + 1e-6);
    }
  }
  EXPECT_GE(lo, -0.8 - 1e-6);
  EXPECT_LE(hi, 0.8 + 1e-6);
  EXPECT_GT(hi - lo, 0.8);  // it does roll
  // 6.5 m beyond a wall the slope has reached 0.6-1.0 of slope_height_m.
  for (const auto& [x, y] : {std::pair{14.5, 0.0}, {0.0, -14.5}, {-14.5, 3.0}}) {
    EXPECT_GE(snow->HeightAt(x, y), 0.6 * sc.slope_height_m() - 0.4 * 0.8 - 1e-6);
  }
  EXPECT_EQ(snow->HeightAt(snow->XMin(), 0.0), 0.0);
  EXPECT_TRUE(TerrainOf(MakeScene(config::EnvConfig::FOREST)->Background(arena, sc, 3))->flat());
}

}  // namespace
}  // namespace cfsnav::actor::env
