#include "common/config/config_text.h"

#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include "common/config/config_loader.h"
#include "common/config/config_override.h"

namespace cfsnav {
namespace {

using google::protobuf::util::MessageDifferencer;

TEST(ConfigTextTest, EffectiveTextSpellsOutDefaults) {
  const std::string text = EffectiveConfigText(config::Config());
  for (const char* expected : {"num_uavs: 8", "width: 84", "frame_stack: 4", "scene: PLAYGROUND", "enabled: true",
                               "run_dir: \"runs/default\"", "target_entropy: -3"}) {
    EXPECT_NE(text.find(expected), std::string::npos) << expected;
  }
}

TEST(ConfigTextTest, PrintedConfigLoadsBackToTheSameConfig) {
  for (const char* path : {"configs/quickstart.pbtxt", "configs/paper/train_playground.pbtxt"}) {
    auto cfg = LoadConfigFile(path);
    ASSERT_TRUE(cfg.ok()) << cfg.status().message();
    ASSERT_TRUE(
        ApplyOverrides(
            {"env.obstacles[0]={shape: TRIANGLE count: 3 min_size: 0.75}", "sac.decoder_latent_lambda=1.5e-6"}, &*cfg)
            .ok());
    const std::string text = EffectiveConfigText(*cfg);
    const auto reloaded = ParseConfigText(text, "printed");
    ASSERT_TRUE(reloaded.ok()) << reloaded.status().message();
    EXPECT_TRUE(MessageDifferencer::Equals(*reloaded, WithExplicitDefaults(*cfg))) << path;
    EXPECT_EQ(EffectiveConfigText(*reloaded), text) << path;
  }
}

TEST(ConfigTextTest, ExplicitDefaultsDoNotChangeAnyValue) {
  config::Config cfg;
  ASSERT_TRUE(ApplyOverrides({"env.num_uavs=3"}, &cfg).ok());
  const config::Config full = WithExplicitDefaults(cfg);
  EXPECT_TRUE(full.env().has_arena_x());
  EXPECT_EQ(full.env().num_uavs(), 3);
  EXPECT_FLOAT_EQ(full.env().arena_x(), cfg.env().arena_x());
}

// What is written down of a config holds no secret, and still loads and validates.
TEST(ConfigTextTest, TheWrittenConfigHoldsTheTokenRedactedAndStillLoads) {
  config::Config cfg;
  ASSERT_TRUE(ApplyOverrides({"dashboard.bind_address=0.0.0.0", "dashboard.access_token=s3cret-token"}, &cfg).ok());
  const std::string text = EffectiveConfigText(WithSecretsRedacted(cfg));
  EXPECT_EQ(text.find("s3cret-token"), std::string::npos) << text;
  EXPECT_NE(text.find("access_token: \"<redacted>\""), std::string::npos) << text;
  const auto reloaded = ParseConfigText(text, "config.pbtxt");
  ASSERT_TRUE(reloaded.ok()) << reloaded.status().message();
  EXPECT_EQ(reloaded->dashboard().access_token(), kRedactedSecret);
  EXPECT_EQ(cfg.dashboard().access_token(), "s3cret-token");  // the running config keeps it
  config::Config by_file;
  ASSERT_TRUE(ApplyOverrides({"dashboard.access_token_file=/run/secrets/token"}, &by_file).ok());
  EXPECT_EQ(WithSecretsRedacted(by_file).dashboard().access_token_file(), "/run/secrets/token");
  EXPECT_FALSE(WithSecretsRedacted(by_file).dashboard().has_access_token());
}

}  // namespace
}  // namespace cfsnav
