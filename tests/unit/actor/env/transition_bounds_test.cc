// obs::TransitionBounds against what it bounds: the reward formula's extremes, and every reward
// and vector observation of real episodes flown with extreme random actions, noise on, in both
// action modes and on terrain.
#include "common/obs/transition_bounds.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "actor/env/reward.h"
#include "actor/env/swarm_env.h"
#include "common/config/config_loader.h"

namespace cfsnav::actor::env {
namespace {

TEST(TransitionBoundsTest, HoldEveryExtremeOfTheRewardFormula) {
  config::Config c;
  c.mutable_reward()->set_arrival_reward(5);  // below the collision penalty's size
  c.mutable_reward()->set_collision_reward(-40);
  c.mutable_reward()->set_avoid_weight(2);
  const obs::TransitionBounds b = obs::TransitionBounds::FromConfig(c);
  const double step_m = 1.5 * c.env().action_period_s();  // the default top speed for one action
  const double r = c.env().goal_radius();
  for (const RewardInputs& in : {RewardInputs{step_m, 0.0, true, 0.0}, RewardInputs{0.0, step_m + r, true, 0.0},
                                 RewardInputs{r + step_m, r, false, 0.0}, RewardInputs{r, r + step_m, false, 0.0},
                                 RewardInputs{r + step_m, r, false, 100.0}}) {
    EXPECT_LE(std::abs(ComputeReward(c.reward(), r, in).total()), b.max_abs_reward);
  }
  EXPECT_NEAR(b.max_abs_reward, 40 + std::max(5.0, 3 * step_m), 1e-6);
}

// Full-scale random actions (mostly at the limits) for whole episodes.
void ExpectEpisodesInside(const config::Config& c, int episodes) {
  const obs::TransitionBounds b = obs::TransitionBounds::FromConfig(c);
  auto env = SwarmEnv::Create(c, 3);
  ASSERT_TRUE(env.ok()) << env.status().message();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<float> u(-1.5f, 1.5f);
  const auto expect_vec_inside = [&](const SwarmEnv& e) {
    for (int i = 0; i < e.num_uavs(); ++i) {
      const float* v = &e.vector_obs()[i * obs::kVectorObsDim];
      EXPECT_LE(std::hypot(v[0], v[1], v[2]), b.max_goal_distance);
      for (int d = 0; d < 3; ++d) EXPECT_LE(std::abs(v[3 + d]), b.max_abs_velocity[d]) << "component " << d;
    }
  };
  double largest_reward = 0;
  for (int episode = 0; episode < episodes; ++episode) {
    ASSERT_TRUE((*env)->Reset(episode + 1).ok());
    expect_vec_inside(**env);
    for (bool over = false; !over;) {
      std::vector<float> act(3 * static_cast<std::size_t>((*env)->num_uavs()));
      for (float& a : act) a = std::clamp(u(rng), -1.0f, 1.0f);
      auto out = (*env)->Step(act);
      ASSERT_TRUE(out.ok()) << out.status().message();
      for (float r : out->reward) {
        EXPECT_LE(std::abs(r), b.max_abs_reward);
        largest_reward = std::max(largest_reward, double{std::abs(r)});
      }
      expect_vec_inside(**env);
      over = out->episode_over;
    }
  }
  EXPECT_GT(largest_reward, 0);  // the episodes did end in rewards, not in an idle volume
}

config::Config Small(config::EnvConfig::Scene scene) {
  config::Config c;
  c.mutable_env()->set_scene(scene);
  c.mutable_env()->set_num_uavs(6);
  c.mutable_env()->set_max_episode_steps(60);
  c.mutable_camera()->set_width(16);
  c.mutable_camera()->set_height(16);
  auto* o = c.mutable_env()->add_obstacles();
  o->set_shape(config::ObstacleSpec::CYLINDER);
  o->set_count(3);
  return c;
}

TEST(TransitionBoundsTest, HoldEveryStepOfRealEpisodesWithTheRealismProfile) {
  config::Config c = Small(config::EnvConfig::SNOW_MOUNTAIN);
  ASSERT_TRUE(LoadTextProtoFile("configs/realism/airsim_ros.pbtxt", "realism profile", c.mutable_realism()).ok());
  ExpectEpisodesInside(c, 4);
}

TEST(TransitionBoundsTest, HoldEveryStepOfRealEpisodesFlownLaterally) {
  config::Config c = Small(config::EnvConfig::GRASSLAND);
  c.mutable_uav()->set_action_mode(config::UavConfig::LATERAL);
  c.mutable_uav()->set_min_forward_speed(-1);
  c.mutable_uav()->set_velocity_time_constant_s(0.01f);
  ExpectEpisodesInside(c, 4);
}

TEST(TransitionBoundsTest, GrowWithTheConfigAndItsNoise) {
  config::Config c;
  const obs::TransitionBounds quiet = obs::TransitionBounds::FromConfig(c);
  EXPECT_DOUBLE_EQ(quiet.max_abs_velocity[0], 1.5);
  EXPECT_DOUBLE_EQ(quiet.max_abs_velocity[2], 0.5);
  EXPECT_GT(quiet.max_goal_distance, std::hypot(16.0, 16.0, 4.0));
  c.mutable_realism()->set_velocity_noise_mps(0.1f);
  c.mutable_realism()->set_yaw_rate_noise_radps(0.2f);
  c.mutable_realism()->set_goal_noise_vertical_m(1);
  c.mutable_env()->set_arena_x(100);
  const obs::TransitionBounds noisy = obs::TransitionBounds::FromConfig(c);
  EXPECT_NEAR(noisy.max_abs_velocity[0], 1.5 + obs::kNoiseSigmas * 0.1, 1e-6);
  EXPECT_NEAR(noisy.max_abs_velocity[2], 0.5 + obs::kNoiseSigmas * 0.2, 1e-6);
  // The arena's diagonal (its height with the ground's relief of +-0.75 m) and 16 sigma of the goal noise.
  EXPECT_NEAR(noisy.max_goal_distance - quiet.max_goal_distance,
              std::hypot(100.0, 16.0, 5.5) - std::hypot(16.0, 16.0, 5.5) + obs::kNoiseSigmas * 1.0, 1e-4);
}

}  // namespace
}  // namespace cfsnav::actor::env
