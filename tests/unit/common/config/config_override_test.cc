#include "common/config/config_override.h"

#include <gtest/gtest.h>

namespace cfsnav {
namespace {

TEST(ConfigOverrideTest, SetsScalarsOfEveryKind) {
  config::Config cfg;
  ASSERT_TRUE(ApplyOverrides({"env.num_uavs=12", "sac.critic_lr=3e-4", "env.scene=FOREST", "network.cfs.enabled=false",
                              "learner.run_dir=runs/a b", "seed=99"},
                             &cfg)
                  .ok());
  EXPECT_EQ(cfg.env().num_uavs(), 12);
  EXPECT_FLOAT_EQ(cfg.sac().critic_lr(), 3e-4f);
  EXPECT_EQ(cfg.env().scene(), config::EnvConfig::FOREST);
  EXPECT_FALSE(cfg.network().cfs().enabled());
  EXPECT_EQ(cfg.learner().run_dir(), "runs/a b");
  EXPECT_EQ(cfg.seed(), 99u);
}

// @FILE: a message field's text from a file (the realism profiles), replacing the field whole;
// a missing or malformed file is refused naming it.
TEST(ConfigOverrideTest, AMessageFieldTakesItsTextFromAFile) {
  config::Config cfg;
  cfg.mutable_realism()->set_command_noise(0.5f);
  ASSERT_TRUE(ApplyOverrides({"realism=@configs/realism/airsim_ros.pbtxt"}, &cfg).ok());
  EXPECT_TRUE(cfg.realism().asynchronous_decisions());
  EXPECT_FLOAT_EQ(cfg.realism().command_latency_s(), 0.1f);
  EXPECT_EQ(cfg.realism().command_noise(), 0.0f);  // replaced, not merged
  const Status missing = ApplyOverride("realism=@no/such.pbtxt", &cfg);
  EXPECT_EQ(missing.code(), StatusCode::kNotFound);
  EXPECT_NE(missing.message().find("no/such.pbtxt"), std::string::npos) << missing.message();
  // A device would be read forever: refused, as any file that is not a regular one.
  const Status device = ApplyOverride("realism=@/dev/zero", &cfg);
  EXPECT_EQ(device.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(device.message().find("/dev/zero: not a regular file"), std::string::npos) << device.message();
  const Status wrong = ApplyOverride("realism=@configs/quickstart.pbtxt", &cfg);  // a Config, not a RealismConfig
  EXPECT_EQ(wrong.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(wrong.message().find("configs/quickstart.pbtxt"), std::string::npos) << wrong.message();
}

TEST(ConfigOverrideTest, LaterOverridesWin) {
  config::Config cfg;
  ASSERT_TRUE(ApplyOverrides({"env.num_uavs=12", "env.num_uavs=14"}, &cfg).ok());
  EXPECT_EQ(cfg.env().num_uavs(), 14);
}

TEST(ConfigOverrideTest, IndexesAndAppendsRepeatedMessages) {
  config::Config cfg;
  ASSERT_TRUE(ApplyOverrides({"env.obstacles[0]={shape: CYLINDER count: 4}", "env.obstacles[1].shape=SPHERE",
                              "env.obstacles[0].count=5"},
                             &cfg)
                  .ok());
  ASSERT_EQ(cfg.env().obstacles_size(), 2);
  EXPECT_EQ(cfg.env().obstacles(0).shape(), config::ObstacleSpec::CYLINDER);
  EXPECT_EQ(cfg.env().obstacles(0).count(), 5);
  EXPECT_EQ(cfg.env().obstacles(1).shape(), config::ObstacleSpec::SPHERE);
}

TEST(ConfigOverrideTest, UnknownFieldNamesItAndItsMessage) {
  config::Config cfg;
  EXPECT_EQ(ApplyOverride("env.num_uav=3", &cfg).message(),
            "--set env.num_uav=3: unknown field \"num_uav\" in EnvConfig");
}

TEST(ConfigOverrideTest, WrongTypeIsRefusedAndLeavesTheFieldAlone) {
  config::Config cfg;
  const Status s = ApplyOverride("env.num_uavs=abc", &cfg);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(s.message(), "--set env.num_uavs=abc: expected integer, got: abc");
  EXPECT_FALSE(cfg.env().has_num_uavs());
  EXPECT_FALSE(ApplyOverride("env.scene=MARS", &cfg).ok());
  EXPECT_FALSE(ApplyOverride("network.cfs.enabled=maybe", &cfg).ok());
}

TEST(ConfigOverrideTest, MalformedAssignmentsAreRefused) {
  config::Config cfg;
  EXPECT_EQ(ApplyOverride("env.num_uavs", &cfg).message(), "--set env.num_uavs: expected path.to.field=value");
  EXPECT_FALSE(ApplyOverride("=3", &cfg).ok());
  EXPECT_FALSE(ApplyOverride("env..num_uavs=3", &cfg).ok());
  EXPECT_FALSE(ApplyOverride("env.num_uavs.x=3", &cfg).ok());
  EXPECT_FALSE(ApplyOverride("env.obstacles.count=3", &cfg).ok());
  EXPECT_FALSE(ApplyOverride("env.obstacles[3].count=3", &cfg).ok());
  EXPECT_FALSE(ApplyOverride("env[0].num_uavs=3", &cfg).ok());
  EXPECT_FALSE(ApplyOverride("env.obstacles[x].count=3", &cfg).ok());
}

}  // namespace
}  // namespace cfsnav
