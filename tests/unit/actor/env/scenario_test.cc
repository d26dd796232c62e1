#include "actor/env/scenario.h"

#include <gtest/gtest.h>

namespace cfsnav::actor::env {
namespace {

TEST(ScenarioTest, SceneObstaclesInitialisationAndSwarmSize) {
  config::Config cfg;
  cfg.mutable_env()->add_obstacles()->set_count(9);  // replaced once the scenario names obstacles
  ASSERT_TRUE(ApplyScenario("snow_mountain/cube:2/sphere:3/circle/uavs:10", &cfg).ok());
  const config::EnvConfig& env = cfg.env();
  EXPECT_EQ(env.scene(), config::EnvConfig::SNOW_MOUNTAIN);
  ASSERT_EQ(env.obstacles_size(), 2);
  EXPECT_EQ(env.obstacles(0).shape(), config::ObstacleSpec::CUBE);
  EXPECT_EQ(env.obstacles(0).count(), 2);
  EXPECT_EQ(env.obstacles(1).shape(), config::ObstacleSpec::SPHERE);
  EXPECT_EQ(env.initialisation(), config::EnvConfig::CIRCLE);
  EXPECT_EQ(env.num_uavs(), 10);
}

TEST(ScenarioTest, ASceneAloneKeepsTheConfigsObstacles) {
  config::Config cfg;
  cfg.mutable_env()->add_obstacles()->set_count(3);
  ASSERT_TRUE(ApplyScenario("forest", &cfg).ok());
  const config::EnvConfig& env = cfg.env();
  EXPECT_EQ(env.scene(), config::EnvConfig::FOREST);
  EXPECT_EQ(env.obstacles_size(), 1);
}

// A training run's head-on pairs do not carry into a scenario, so that a study meets every
// policy with the same episodes; head_on asks for them (random pairs, not level).
TEST(ScenarioTest, TheHeadOnCurriculumIsClearedAndHeadOnAsksForPairs) {
  config::Config cfg;
  cfg.mutable_env()->set_head_on_pair_fraction(0.5f);
  cfg.mutable_env()->set_head_on_pairs_level(true);
  config::Config plain = cfg, pairs = cfg;
  ASSERT_TRUE(ApplyScenario("playground/uavs:8", &plain).ok());
  EXPECT_FALSE(plain.env().has_head_on_pair_fraction());
  EXPECT_FALSE(plain.env().head_on_pairs_level());
  ASSERT_TRUE(ApplyScenario("playground/head_on/uavs:2", &pairs).ok());
  EXPECT_EQ(pairs.env().head_on_pair_fraction(), 1.0f);
  EXPECT_FALSE(pairs.env().head_on_pairs_level());
  EXPECT_EQ(pairs.env().num_uavs(), 2);
}

TEST(ScenarioTest, BadNamesAreRefusedNamingThePartAndChangeNothing) {
  config::Config cfg;
  const std::pair<const char*, const char*> cases[] = {
      {"mars", "unknown scene \"mars\""},
      {"forest/pyramid:3", "unknown obstacle shape \"pyramid\""},
      {"forest/cylinder:x", "\"cylinder:x\" needs a count"},
      {"forest/spiral", "unknown part \"spiral\""},
      {"forest/realism:../../etc/passwd", "a name of letters, digits, _ and -"},
      {"forest/realism:no_such_profile", "configs/realism/no_such_profile.pbtxt"},
      {"", "empty"},
  };
  for (const auto& [name, expected] : cases) {
    const Status s = ApplyScenario(name, &cfg);
    EXPECT_EQ(s.code() == StatusCode::kInvalidArgument || s.code() == StatusCode::kNotFound, true) << name;
    EXPECT_NE(s.message().find(expected), std::string::npos) << s.message();
  }
  EXPECT_EQ(cfg.env().scene(), config::EnvConfig::PLAYGROUND);
}

TEST(ScenarioTest, CircleReadingsAndRealismParts) {
  for (const auto& [part, init] : {std::pair{"circle", config::EnvConfig::CIRCLE},
                                   {"circle_jitter", config::EnvConfig::CIRCLE_JITTER},
                                   {"disc", config::EnvConfig::DISC},
                                   {"random", config::EnvConfig::RANDOM}}) {
    config::Config cfg;
    ASSERT_TRUE(ApplyScenario(std::string("forest/") + part + "/uavs:8", &cfg).ok()) << part;
    EXPECT_EQ(cfg.env().initialisation(), init) << part;
  }
  // The shipped profile replaces the config's realism; lockstep clears it. (Tests run in the
  // source tree, as the suite "paper" is read.)
  config::Config cfg;
  cfg.mutable_realism()->set_command_noise(0.3f);
  config::Config profiled = cfg, lockstep = cfg;
  ASSERT_TRUE(ApplyScenario("forest/disc/realism:airsim_ros", &profiled).ok());
  EXPECT_EQ(profiled.realism().command_noise(), 0.0f);
  EXPECT_TRUE(profiled.realism().asynchronous_decisions());
  EXPECT_GT(profiled.realism().command_latency_s(), 0.0f);
  ASSERT_TRUE(ApplyScenario("forest/lockstep", &lockstep).ok());
  EXPECT_FALSE(lockstep.has_realism());
}

}  // namespace
}  // namespace cfsnav::actor::env
