#include "actor/env/reward.h"

#include <gtest/gtest.h>

namespace cfsnav::actor::env {
namespace {

// Paper defaults: arrival 50, w_goal 3, collision -10, w_avoid 0.05, d_safe 5, goal radius 0.5.
const config::RewardConfig kPaper;

TEST(RewardTest, ArrivalGivesTheBonusInsteadOfProgress) {
  const auto r = ComputeReward(kPaper, 0.5, {1.0, 0.4, false, 10.0});
  EXPECT_TRUE(r.arrived);
  EXPECT_DOUBLE_EQ(r.goal, 50.0);
  EXPECT_DOUBLE_EQ(r.avoid, 0.0);
}

TEST(RewardTest, ProgressIsWeightedAndCanBeNegative) {
  EXPECT_DOUBLE_EQ(ComputeReward(kPaper, 0.5, {4.0, 3.5, false, 10.0}).goal, 1.5);
  EXPECT_DOUBLE_EQ(ComputeReward(kPaper, 0.5, {4.0, 4.2, false, 10.0}).goal, 3.0 * -0.2);
}

TEST(RewardTest, CollisionGivesThePenaltyInsteadOfTheSafetyTerm) {
  const auto r = ComputeReward(kPaper, 0.5, {4.0, 4.0, true, 0.1});
  EXPECT_DOUBLE_EQ(r.avoid, -10.0);
  EXPECT_DOUBLE_EQ(r.total(), -10.0);
}

TEST(RewardTest, SafetyPenaltyGrowsBelowTheSafeDistance) {
  EXPECT_NEAR(ComputeReward(kPaper, 0.5, {4.0, 4.0, false, 2.0}).avoid, -0.05 * 3.0, 1e-7);  // 0.05 is a float
  EXPECT_DOUBLE_EQ(ComputeReward(kPaper, 0.5, {4.0, 4.0, false, 5.0}).avoid, 0.0);
  EXPECT_DOUBLE_EQ(ComputeReward(kPaper, 0.5, {4.0, 4.0, false, 20.0}).avoid, 0.0);
}

}  // namespace
}  // namespace cfsnav::actor::env
