#include "actor/env/scenes/scene.h"

#include <cmath>

#include <gtest/gtest.h>

namespace cfsnav::actor::env {
namespace {

class SceneTest : public ::testing::TestWithParam<config::EnvConfig::Scene> {};

TEST_P(SceneTest, SceneryStaysOutsideTheFlightVolumeAndIsSeeded) {
  const auto scene = MakeScene(GetParam());
  const ArenaSize arena;
  const Geometry g = scene->Background(arena, 4);
  ASSERT_FALSE(g.empty());
  EXPECT_EQ(g.front().role, PrimitiveRole::kGround);
  const double half_diagonal = 0.5 * std::hypot(arena.x, arena.y);
  for (std::size_t i = 1; i < g.size(); ++i) {
    EXPECT_GT(std::hypot(g[i].center.x(), g[i].center.y()) - g[i].FootprintRadius(), half_diagonal - 1e-9)
        << scene->name() << " primitive " << i;
  }
  const Geometry again = scene->Background(arena, 4);
  ASSERT_EQ(again.size(), g.size());
  for (std::size_t i = 0; i < g.size(); ++i) EXPECT_EQ(again[i].center, g[i].center);
}

INSTANTIATE_TEST_SUITE_P(AllScenes, SceneTest,
                         ::testing::Values(config::EnvConfig::PLAYGROUND, config::EnvConfig::GRASSLAND,
                                           config::EnvConfig::SNOW_MOUNTAIN, config::EnvConfig::FOREST),
                         [](const ::testing::TestParamInfo<config::EnvConfig::Scene>& info) {
                           return config::EnvConfig::Scene_Name(info.param);
                         });

TEST(SceneTest, BackgroundsDifferBeyondTheArena) {
  const ArenaSize arena;
  EXPECT_EQ(MakeScene(config::EnvConfig::PLAYGROUND)->Background(arena, 1).size(), 1u);  // ground only
  EXPECT_GT(MakeScene(config::EnvConfig::FOREST)->Background(arena, 1).size(), 100u);
  EXPECT_GT(MakeScene(config::EnvConfig::SNOW_MOUNTAIN)->Background(arena, 1).size(), 10u);
}

}  // namespace
}  // namespace cfsnav::actor::env
