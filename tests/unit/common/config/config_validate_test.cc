#include "common/config/config_validate.h"

#include <gtest/gtest.h>

#include "common/config/config_override.h"

namespace cfsnav {
namespace {

// The error Validate() gives for the default config with `overrides` applied.
std::string ErrorWith(const std::vector<std::string>& overrides) {
  config::Config cfg;
  const Status applied = ApplyOverrides(overrides, &cfg);
  if (!applied.ok()) return "override failed: " + applied.message();
  const Status s = Validate(cfg);
  return s.ok() ? "OK" : s.message();
}

TEST(ConfigValidateTest, DefaultsAreValid) { EXPECT_EQ(ErrorWith({}), "OK"); }

TEST(ConfigValidateTest, ClosedRangesNameFieldValueAndBounds) {
  EXPECT_EQ(ErrorWith({"env.num_uavs=0"}), "env.num_uavs = 0: must be in [1, 64]");
  EXPECT_EQ(ErrorWith({"env.num_uavs=65"}), "env.num_uavs = 65: must be in [1, 64]");
  EXPECT_EQ(ErrorWith({"env.num_uavs=64"}), "OK");
}

TEST(ConfigValidateTest, OpenAndOneSidedBounds) {
  EXPECT_EQ(ErrorWith({"uav.collision_radius=0"}), "uav.collision_radius = 0: must be in (0, 5]");
  EXPECT_EQ(ErrorWith({"sac.critic_lr=0"}), "sac.critic_lr = 0: must be > 0");
  EXPECT_EQ(ErrorWith({"camera.horizontal_fov_deg=180"}), "camera.horizontal_fov_deg = 180: must be in (0, 180)");
  EXPECT_EQ(ErrorWith({"reward.collision_reward=1"}), "reward.collision_reward = 1: must be <= 0");
}

TEST(ConfigValidateTest, NonFiniteFloatsAreRefused) {
  EXPECT_EQ(ErrorWith({"reward.arrival_reward=nan"}), "reward.arrival_reward = nan: must be finite");
  EXPECT_EQ(ErrorWith({"sac.critic_lr=inf"}), "sac.critic_lr = inf: must be finite");
}

TEST(ConfigValidateTest, RepeatedMessagesAreCheckedWithTheirIndex) {
  EXPECT_EQ(ErrorWith({"env.obstacles[0].count=4", "env.obstacles[1].count=-1"}),
            "env.obstacles[1].count = -1: must be in [0, 256]");
  EXPECT_EQ(ErrorWith({"env.obstacles[0].min_size=2", "env.obstacles[0].max_size=1"}),
            "env.obstacles[0].min_size = 2: must be <= env.obstacles[0].max_size (1)");
}

TEST(ConfigValidateTest, CrossFieldRules) {
  EXPECT_EQ(ErrorWith({"uav.min_forward_speed=2"}), "uav.min_forward_speed = 2: must be < uav.max_forward_speed (1.5)");
  EXPECT_EQ(ErrorWith({"camera.min_range=30"}), "camera.min_range = 30: must be < camera.max_range (20)");
  EXPECT_EQ(ErrorWith({"network.log_std_min=3"}), "network.log_std_min = 3: must be < network.log_std_max (2)");
  EXPECT_EQ(ErrorWith({"env.circle_radius=7.9"}),
            "env.circle_radius = 7.9: the circle (plus uav.collision_radius) must fit in the arena (half-width 8)");
  EXPECT_EQ(ErrorWith({"env.head_on_pairs_level=true"}),
            "env.head_on_pairs_level = true: no pair is drawn head-on (env.head_on_pair_fraction = 0)");
  EXPECT_EQ(ErrorWith({"env.head_on_pairs_level=true", "env.head_on_pair_fraction=0.5"}), "OK");
  EXPECT_EQ(ErrorWith({"env.action_period_s=0.205"}),
            "env.action_period_s = 0.205: must be a whole number of physics steps (env.physics_rate_hz = 100)");
  EXPECT_EQ(ErrorWith({"replay.min_size_to_sample=64"}),
            "replay.min_size_to_sample = 64: must be >= sac.batch_size (128)");
  EXPECT_EQ(ErrorWith({"replay.capacity=500"}), "replay.min_size_to_sample = 1000: must be <= replay.capacity (500)");
  EXPECT_EQ(ErrorWith({"camera.depth_bits=12"}), "camera.depth_bits = 12: must be 8 or 16");
  // Issue 31: the circle's readings must fit the arena, the world's timing be causal.
  EXPECT_EQ(ErrorWith({"env.initialisation=CIRCLE_JITTER", "env.circle_radius=7.5"}),
            "env.circle_jitter_position_m = 0.5: the jittered circle (env.circle_radius 7.5 plus "
            "uav.collision_radius) must fit in the arena (half-width 8)");
  EXPECT_EQ(ErrorWith({"env.initialisation=CIRCLE_JITTER", "env.circle_jitter_height_m=1.9"}),
            "env.circle_jitter_height_m = 1.9: starts at env.circle_height 2 plus or minus it (and "
            "uav.collision_radius) must stay between the ground and env.arena_z (4)");
  EXPECT_EQ(ErrorWith({"env.initialisation=CIRCLE", "env.circle_jitter_height_m=1.9"}), "OK");  // unused
  EXPECT_EQ(ErrorWith({"env.initialisation=DISC", "env.min_start_goal_distance=12"}),
            "env.min_start_goal_distance = 12: the disc (env.circle_radius 6) has no start that far from its "
            "mirrored goal");
  EXPECT_EQ(ErrorWith({"env.initialisation=DISC", "env.circle_radius=9"}),
            "env.circle_radius = 9: the circle (plus uav.collision_radius) must fit in the arena (half-width 8)");
  EXPECT_EQ(ErrorWith({"realism.command_latency_s=0.05", "realism.command_latency_jitter_s=0.1"}),
            "realism.command_latency_jitter_s = 0.1: must be <= realism.command_latency_s (0.05): a command "
            "cannot take effect before it was computed");
  EXPECT_EQ(ErrorWith({"realism.invalid_pixel_fraction=0.7"}),
            "realism.invalid_pixel_fraction = 0.7: must be in [0, 0.5]");
  EXPECT_EQ(ErrorWith({"camera.samples_per_pixel=9"}), "camera.samples_per_pixel = 9: must be in [1, 8]");
  EXPECT_EQ(ErrorWith({"camera.width=16"}), "OK");
  EXPECT_EQ(ErrorWith({"camera.width=85"}),
            "camera.width = 85: must have the parity of camera.height (84) for the RAE decoder");
  EXPECT_EQ(ErrorWith({"camera.width=85", "camera.height=63"}), "OK");
  EXPECT_EQ(ErrorWith({"camera.width=16", "network.num_conv_layers=5"}),
            "camera.width = 16: too small for network.num_conv_layers = 5");
  EXPECT_EQ(ErrorWith({"network.cfs.on_visual_latent=false", "network.cfs.on_hidden1=false"}),
            "network.cfs.enabled = true: at least one of on_visual_latent, on_actor_input, on_hidden1, "
            "on_hidden2 must be true");
  EXPECT_EQ(
      ErrorWith({"network.cfs.enabled=false", "network.cfs.on_visual_latent=false", "network.cfs.on_hidden1=false"}),
      "OK");
  // The CFS variants (issue 18): a schedule needs a larger start and a length; L0 only with
  // the hard concrete, which has no eps.
  EXPECT_EQ(ErrorWith({"network.cfs.eps_start=1e-2", "network.cfs.eps_anneal_updates=1000"}), "OK");
  EXPECT_EQ(ErrorWith({"network.cfs.eps_start=1e-9", "network.cfs.eps_anneal_updates=1000"}),
            "network.cfs.eps_start = 1e-09: must be above network.cfs.eps (1e-08), the value it anneals to");
  EXPECT_EQ(ErrorWith({"network.cfs.eps_start=1e-2"}),
            "network.cfs.eps_anneal_updates = 0: must be >= 1 with network.cfs.eps_start set");
  EXPECT_EQ(ErrorWith({"network.cfs.gate=HARD_CONCRETE", "network.cfs.eps_start=1e-2",
                       "network.cfs.eps_anneal_updates=1000"}),
            "network.cfs.eps_start = 0.01: the HARD_CONCRETE gate has no eps to schedule");
  EXPECT_EQ(ErrorWith({"network.cfs.l0_weight=0.01"}),
            "network.cfs.l0_weight = 0.01: only the HARD_CONCRETE gate has an L0 penalty (network.cfs.gate)");
  EXPECT_EQ(ErrorWith({"network.cfs.gate=HARD_CONCRETE", "network.cfs.l0_weight=0.01"}), "OK");
  EXPECT_EQ(ErrorWith({"network.cfs.gate=HARD_CONCRETE", "network.cfs.l0_anneal_updates=500"}),
            "network.cfs.l0_anneal_updates = 500: schedules an L0 penalty, but network.cfs.l0_weight is 0");
  EXPECT_EQ(
      ErrorWith({"network.cfs.gate=HARD_CONCRETE", "network.cfs.l0_weight=3", "network.cfs.l0_anneal_updates=500"}),
      "OK");
  EXPECT_EQ(ErrorWith({"network.cfs.gate=STRAIGHT_THROUGH"}), "OK");
  EXPECT_EQ(ErrorWith({"dashboard.bind_address=0.0.0.0"}),
            "dashboard.bind_address = \"0.0.0.0\": a non-loopback address needs dashboard.access_token_file (or "
            "access_token)");
  EXPECT_EQ(ErrorWith({"dashboard.bind_address=0.0.0.0", "dashboard.access_token=s3cret"}), "OK");
  EXPECT_EQ(ErrorWith({"dashboard.bind_address=0.0.0.0", "dashboard.access_token_file=/run/secrets/token"}), "OK");
  EXPECT_EQ(ErrorWith({"dashboard.access_token=s3cret", "dashboard.access_token_file=/run/secrets/token"}),
            "dashboard.access_token_file = \"/run/secrets/token\": give the token either there or in "
            "dashboard.access_token, not both");
  EXPECT_EQ(ErrorWith({"logging.level=loud"}),
            "logging.level = \"loud\": must be one of trace, debug, info, warn, error, critical, off");
  EXPECT_EQ(ErrorWith({"transport.topic_prefix=a b"}),
            "transport.topic_prefix = \"a b\": must be non-empty letters, digits, '_' or '/'");
}

TEST(ConfigValidateTest, EncoderOutputSizeFollowsTheConvStack) {
  EXPECT_EQ(EncoderOutputSize(84, 4), 35);
  EXPECT_EQ(EncoderOutputSize(64, 4), 25);
  EXPECT_EQ(EncoderOutputSize(64, 1), 31);
  EXPECT_EQ(EncoderOutputSize(16, 4), 1);
  EXPECT_LT(EncoderOutputSize(16, 5), 1);
}

}  // namespace
}  // namespace cfsnav
