#include "common/metrics/training_keys.h"

#include <set>
#include <string>

#include <gtest/gtest.h>

#include "common/metrics/episode_outcome.h"

namespace cfsnav::metrics::training {
namespace {

TEST(TrainingKeysTest, FamiliesJoinTheirPrefixAndMember) {
  EXPECT_EQ(RefusedKey("shape"), "refused_shape");
  EXPECT_EQ(TrainerSecondsKey("wait"), "learner_seconds_wait");
  EXPECT_EQ(ActorMeanKey("yaw"), "actor_mean_yaw");
  EXPECT_EQ(ActorSecondsKey("held_back"), "seconds_held_back");
  EXPECT_EQ(MaskKey(MaskStat::kZeroFraction, "latent"), "cfs_zero_fraction_latent");
  EXPECT_EQ(MaskKey(MaskStat::kGateP90, "hidden1"), "cfs_gate_p90_hidden1");
}

TEST(TrainingKeysTest, EveryNameIsListedOnce) {
  const std::vector<std::string> keys = LineKeys();
  const std::set<std::string> unique(keys.begin(), keys.end());
  EXPECT_EQ(unique.size(), keys.size());
  EXPECT_TRUE(unique.contains(std::string(kUpdate)));
  EXPECT_TRUE(unique.contains(EndingRateKey(Outcome::kSceneryCollision)));
  EXPECT_TRUE(unique.contains("cfs_opened_*"));
  EXPECT_TRUE(IsListed("cfs_opened_hidden1", keys));
  EXPECT_TRUE(IsListed("update", keys));
  EXPECT_FALSE(IsListed("updates", keys));
  EXPECT_FALSE(IsListed("cfs_opened", keys));
  const std::vector<std::string> actor = ActorKeys();
  EXPECT_EQ(std::set<std::string>(actor.begin(), actor.end()).size(), actor.size());
}

}  // namespace
}  // namespace cfsnav::metrics::training
