#include "actor/env/scenario.h"

#include <gtest/gtest.h>

namespace cfsnav::actor::env {
namespace {

TEST(ScenarioTest, SceneObstaclesInitialisationAndSwarmSize) {
  config::EnvConfig env;
  env.add_obstacles()->set_count(9);  // replaced once the scenario names obstacles
  ASSERT_TRUE(ApplyScenario("snow_mountain/cube:2/sphere:3/circle/uavs:10", &env).ok());
  EXPECT_EQ(env.scene(), config::EnvConfig::SNOW_MOUNTAIN);
  ASSERT_EQ(env.obstacles_size(), 2);
  EXPECT_EQ(env.obstacles(0).shape(), config::ObstacleSpec::CUBE);
  EXPECT_EQ(env.obstacles(0).count(), 2);
  EXPECT_EQ(env.obstacles(1).shape(), config::ObstacleSpec::SPHERE);
  EXPECT_EQ(env.initialisation(), config::EnvConfig::CIRCLE);
  EXPECT_EQ(env.num_uavs(), 10);
}

TEST(ScenarioTest, ASceneAloneKeepsTheConfigsObstacles) {
  config::EnvConfig env;
  env.add_obstacles()->set_count(3);
  ASSERT_TRUE(ApplyScenario("forest", &env).ok());
  EXPECT_EQ(env.scene(), config::EnvConfig::FOREST);
  EXPECT_EQ(env.obstacles_size(), 1);
}

// A training run's head-on pairs do not carry into a scenario, so that a study meets every
// policy with the same episodes; head_on asks for them (random pairs, not level).
TEST(ScenarioTest, TheHeadOnCurriculumIsClearedAndHeadOnAsksForPairs) {
  config::EnvConfig env;
  env.set_head_on_pair_fraction(0.5f);
  env.set_head_on_pairs_level(true);
  config::EnvConfig plain = env, pairs = env;
  ASSERT_TRUE(ApplyScenario("playground/uavs:8", &plain).ok());
  EXPECT_FALSE(plain.has_head_on_pair_fraction());
  EXPECT_FALSE(plain.head_on_pairs_level());
  ASSERT_TRUE(ApplyScenario("playground/head_on/uavs:2", &pairs).ok());
  EXPECT_EQ(pairs.head_on_pair_fraction(), 1.0f);
  EXPECT_FALSE(pairs.head_on_pairs_level());
  EXPECT_EQ(pairs.num_uavs(), 2);
}

TEST(ScenarioTest, BadNamesAreRefusedNamingThePartAndChangeNothing) {
  config::EnvConfig env;
  const std::pair<const char*, const char*> cases[] = {
      {"mars", "unknown scene \"mars\""},
      {"forest/pyramid:3", "unknown obstacle shape \"pyramid\""},
      {"forest/cylinder:x", "\"cylinder:x\" needs a count"},
      {"forest/spiral", "unknown part \"spiral\""},
      {"", "empty"},
  };
  for (const auto& [name, expected] : cases) {
    const Status s = ApplyScenario(name, &env);
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument) << name;
    EXPECT_NE(s.message().find(expected), std::string::npos) << s.message();
  }
  EXPECT_EQ(env.scene(), config::EnvConfig::PLAYGROUND);
}

}  // namespace
}  // namespace cfsnav::actor::env
