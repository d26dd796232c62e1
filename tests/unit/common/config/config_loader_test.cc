#include "common/config/config_loader.h"

#include <gtest/gtest.h>

namespace cfsnav {
namespace {

TEST(ConfigLoaderTest, EmptyTextGivesThePaperDefaults) {
  const auto cfg = ParseConfigText("", "empty");
  ASSERT_TRUE(cfg.ok()) << cfg.status().message();
  EXPECT_EQ(cfg->env().num_uavs(), 8);
  EXPECT_EQ(cfg->camera().width(), 84);
  EXPECT_EQ(cfg->camera().frame_stack(), 4);
  EXPECT_FLOAT_EQ(cfg->reward().arrival_reward(), 50);
  EXPECT_FLOAT_EQ(cfg->reward().collision_reward(), -10);
  EXPECT_FLOAT_EQ(cfg->sac().critic_tau(), 0.01f);
  EXPECT_FLOAT_EQ(cfg->sac().target_entropy(), -3);
  EXPECT_TRUE(cfg->network().cfs().enabled());
}

TEST(ConfigLoaderTest, ReadsNestedAndRepeatedFields) {
  const auto cfg = ParseConfigText(
      "env { scene: FOREST obstacles { shape: CYLINDER count: 4 } obstacles { shape: SPHERE } }", "inline");
  ASSERT_TRUE(cfg.ok()) << cfg.status().message();
  EXPECT_EQ(cfg->env().scene(), config::EnvConfig::FOREST);
  ASSERT_EQ(cfg->env().obstacles_size(), 2);
  EXPECT_EQ(cfg->env().obstacles(0).count(), 4);
  EXPECT_EQ(cfg->env().obstacles(1).count(), 1);
}

TEST(ConfigLoaderTest, UnknownFieldNamesFileLineColumnAndMessageType) {
  const auto cfg = ParseConfigText("seed: 3\nenv {\n  num_uav: 3\n}\n", "configs/x.pbtxt");
  ASSERT_FALSE(cfg.ok());
  EXPECT_EQ(cfg.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(cfg.status().message(), "configs/x.pbtxt:3:3: unknown field \"num_uav\" in EnvConfig");
}

TEST(ConfigLoaderTest, WrongTypeNamesTheFieldAndTheValue) {
  const auto cfg = ParseConfigText("env {\n  num_uavs: many\n}\n", "c.pbtxt");
  ASSERT_FALSE(cfg.ok());
  EXPECT_EQ(cfg.status().message(), "c.pbtxt:2:13: num_uavs: expected integer, got: many");
}

TEST(ConfigLoaderTest, UnknownEnumNameIsRefused) {
  const auto cfg = ParseConfigText("env { scene: MARS }", "c.pbtxt");
  ASSERT_FALSE(cfg.ok());
  EXPECT_EQ(cfg.status().message(), "c.pbtxt:1:14: unknown enumeration value of \"MARS\" for field \"scene\"");
}

TEST(ConfigLoaderTest, SyntaxErrorsAndDuplicatesAreRefused) {
  EXPECT_FALSE(ParseConfigText("env { num_uavs: 3", "c").ok());
  const auto dup = ParseConfigText("seed: 1\nseed: 2\n", "c");
  ASSERT_FALSE(dup.ok());
  EXPECT_NE(dup.status().message().find("c:2:"), std::string::npos) << dup.status().message();
}

TEST(ConfigLoaderTest, MissingFileIsNotFound) {
  const auto cfg = LoadConfigFile("/nonexistent/config.pbtxt");
  ASSERT_FALSE(cfg.ok());
  EXPECT_EQ(cfg.status().code(), StatusCode::kNotFound);
  EXPECT_EQ(cfg.status().message(), "/nonexistent/config.pbtxt: cannot open config file");
}

TEST(ConfigLoaderTest, ShippedConfigsLoad) {
  for (const char* path : {"configs/quickstart.pbtxt", "configs/paper/train_playground.pbtxt"}) {
    const auto cfg = LoadConfigFile(path);
    EXPECT_TRUE(cfg.ok()) << path << ": " << cfg.status().message();
  }
}

}  // namespace
}  // namespace cfsnav
