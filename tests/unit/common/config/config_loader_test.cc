#include "common/config/config_loader.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "common/config/config_validate.h"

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

// A folder of config files for the base tests, removed after.
class ConfigBaseTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("cfsnav_config_base_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_ / "sub");
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  std::filesystem::path dir_;
};

TEST_F(ConfigBaseTest, AnOverlayReplacesWhatItSetsAndKeepsTheRest) {
  Write("base.pbtxt",
        "seed: 7 env { num_uavs: 4 obstacles { count: 3 } obstacles { count: 5 } } "
        "learner { run_dir: \"runs/a\" max_updates: 100 }");
  // Relative to the overlay's own folder; a list it sets replaces the base's whole.
  const std::string over = Write("sub/over.pbtxt",
                                 "base: \"../base.pbtxt\" env { obstacles { count: 9 } } "
                                 "learner { run_dir: \"runs/b\" }");
  const auto cfg = LoadConfigFile(over);
  ASSERT_TRUE(cfg.ok()) << cfg.status().message();
  EXPECT_FALSE(cfg->has_base());
  EXPECT_EQ(cfg->seed(), 7u);
  EXPECT_EQ(cfg->env().num_uavs(), 4);
  ASSERT_EQ(cfg->env().obstacles_size(), 1);
  EXPECT_EQ(cfg->env().obstacles(0).count(), 9);
  EXPECT_EQ(cfg->learner().run_dir(), "runs/b");
  EXPECT_EQ(cfg->learner().max_updates(), 100);
}

TEST_F(ConfigBaseTest, AChainOfBasesAppliesFromTheBottomUp) {
  Write("a.pbtxt", "seed: 1 env { num_uavs: 2 }");
  Write("b.pbtxt", "base: \"a.pbtxt\" seed: 2");
  const auto cfg = LoadConfigFile(Write("c.pbtxt", "base: \"b.pbtxt\" env { num_uavs: 3 }"));
  ASSERT_TRUE(cfg.ok()) << cfg.status().message();
  EXPECT_EQ(cfg->seed(), 2u);
  EXPECT_EQ(cfg->env().num_uavs(), 3);
}

TEST_F(ConfigBaseTest, AMissingBaseACycleAndAnErrorInABaseAreOneLineNamingTheFiles) {
  const auto missing = LoadConfigFile(Write("m.pbtxt", "base: \"nowhere.pbtxt\""));
  ASSERT_EQ(missing.status().code(), StatusCode::kNotFound);
  EXPECT_NE(missing.status().message().find("m.pbtxt: base = \"nowhere.pbtxt\": no such file"), std::string::npos)
      << missing.status().message();
  Write("x.pbtxt", "base: \"y.pbtxt\"");
  Write("y.pbtxt", "base: \"x.pbtxt\"");
  const auto cycle = LoadConfigFile((dir_ / "x.pbtxt").string());
  ASSERT_EQ(cycle.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(cycle.status().message().find("the bases form a cycle"), std::string::npos) << cycle.status().message();
  EXPECT_EQ(cycle.status().message().find('\n'), std::string::npos);
  Write("bad.pbtxt", "env { num_uav: 3 }");
  const auto bad = LoadConfigFile(Write("on_bad.pbtxt", "base: \"bad.pbtxt\""));
  ASSERT_EQ(bad.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(bad.status().message().find("bad.pbtxt:1:7: unknown field \"num_uav\""), std::string::npos)
      << bad.status().message();
}

TEST(ConfigLoaderTest, ABaseLeftInAConfigTextIsRefusedByValidate) {
  auto cfg = ParseConfigText("base: \"configs/quickstart.pbtxt\"", "<--set>");
  ASSERT_TRUE(cfg.ok());
  const Status s = Validate(*cfg);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("base = \"configs/quickstart.pbtxt\": only a config file names a base"), std::string::npos)
      << s.message();
}

}  // namespace
}  // namespace cfsnav
