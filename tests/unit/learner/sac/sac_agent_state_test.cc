// The agent's checkpoint state, in float32 as it is saved (the f64 build would round).
#include <gtest/gtest.h>

#include "common/policy/policy.h"
#include "learner/sac/sac_agent.h"
#include "tests/support/random_batch.h"

namespace cfsnav::learner::sac {
namespace {

policy::PolicySpec Spec() {
  policy::PolicySpec s;
  s.observation = {.frames = 2, .height = 20, .width = 20, .depth_bits = 8};
  s.num_filters = 4;
  s.latent_dim = 6;
  s.hidden_dim = 16;
  s.cfs.mlp_hidden = 8;
  return s;
}

TEST(SacAgentStateTest, ARestoredAgentContinuesBitForBit) {
  const Batch b = testing::RandomBatch(Spec(), 8, 1);
  SacAgent original(Spec(), SacOptions{}, 5);
  for (int i = 0; i < 3; ++i) original.Update(b);
  checkpoint::Payload state;
  original.SaveState(&state);
  SacAgent restored(Spec(), SacOptions{}, 99);  // another seed: everything must come from the state
  ASSERT_TRUE(restored.LoadState(state).ok());
  EXPECT_EQ(restored.updates(), 3);
  for (int i = 0; i < 3; ++i) {
    const UpdateMetrics a = original.Update(b), r = restored.Update(b);
    EXPECT_EQ(a.critic_loss, r.critic_loss) << i;
    EXPECT_EQ(a.actor_loss, r.actor_loss) << i;
    EXPECT_EQ(a.reconstruction_loss, r.reconstruction_loss) << i;
    EXPECT_EQ(a.alpha, r.alpha) << i;
  }
}

// The checkpoint carries the policy as broadcast, loadable without the learner's networks.
TEST(SacAgentStateTest, TheSavedPolicyLoadsIntoAnActorsPolicy) {
  SacAgent agent(Spec(), SacOptions{}, 5);
  agent.Update(testing::RandomBatch(Spec(), 8, 1));
  checkpoint::Payload state;
  agent.SaveState(&state);
  std::vector<float> broadcast;
  nn::FlattenValues(agent.PolicyParameters(), &broadcast);
  ASSERT_EQ(state.policy_size(), static_cast<int>(broadcast.size()));
  EXPECT_TRUE(std::equal(broadcast.begin(), broadcast.end(), state.policy().begin()));
  policy::Policy policy(Spec());
  EXPECT_TRUE(policy
                  .LoadFlat({state.policy().data(), static_cast<std::size_t>(state.policy_size())},
                            state.architecture_fingerprint(), state.updates())
                  .ok());
}

std::vector<float> Flat(SacAgent& agent) {
  std::vector<float> flat;
  nn::FlattenValues(agent.PolicyParameters(), &flat);
  return flat;
}

// sac.policy_average_tau: the checkpoint's policy is the Polyak average, blended at the end of
// each update that trained the actor (update 0 of actor_update_every 2), left alone between them.
TEST(SacAgentStateTest, WithPolicyAveragingTheSavedPolicyIsThePolyakAverage) {
  const Batch b = testing::RandomBatch(Spec(), 8, 1);
  SacAgent agent(Spec(), SacOptions{.policy_average_tau = 0.25f}, 5);
  const std::vector<float> initial = Flat(agent);
  EXPECT_EQ(agent.EvaluatedPolicy(), initial);
  agent.Update(b);  // an actor update
  const std::vector<float> trained = Flat(agent);
  const std::vector<float> averaged = agent.EvaluatedPolicy();
  ASSERT_EQ(averaged.size(), trained.size());
  std::size_t moved = 0;
  for (std::size_t i = 0; i < averaged.size(); ++i) {
    EXPECT_NEAR(averaged[i], 0.75f * initial[i] + 0.25f * trained[i], 1e-6f) << i;
    moved += trained[i] != initial[i];
  }
  EXPECT_GT(moved, averaged.size() / 2);
  agent.Update(b);  // not an actor update: the trunk moves, the average does not
  EXPECT_EQ(agent.EvaluatedPolicy(), averaged);
  EXPECT_NE(Flat(agent), trained);
  checkpoint::Payload state;
  agent.SaveState(&state);
  EXPECT_TRUE(std::equal(averaged.begin(), averaged.end(), state.policy().begin(), state.policy().end()));
}

// A resumed run's average goes on from the checkpoint's, not from the trained weights.
TEST(SacAgentStateTest, ARestoredAgentKeepsAveragingFromTheCheckpointsAverage) {
  const Batch b = testing::RandomBatch(Spec(), 8, 1);
  const SacOptions options{.policy_average_tau = 0.1f};
  SacAgent original(Spec(), options, 5);
  for (int i = 0; i < 4; ++i) original.Update(b);
  checkpoint::Payload state;
  original.SaveState(&state);
  SacAgent restored(Spec(), options, 99);
  ASSERT_TRUE(restored.LoadState(state).ok());
  EXPECT_EQ(restored.EvaluatedPolicy(), original.EvaluatedPolicy());
  EXPECT_NE(restored.EvaluatedPolicy(), Flat(restored));
  for (int i = 0; i < 2; ++i) {
    original.Update(b);
    restored.Update(b);
  }
  EXPECT_EQ(restored.EvaluatedPolicy(), original.EvaluatedPolicy());
}

TEST(SacAgentStateTest, AnAveragedPolicyOfAnotherSizeIsRefusedAndNothingChanges) {
  SacAgent agent(Spec(), SacOptions{.policy_average_tau = 0.1f}, 5);
  checkpoint::Payload state;
  agent.SaveState(&state);
  state.mutable_policy()->RemoveLast();
  SacAgent other(Spec(), SacOptions{.policy_average_tau = 0.1f}, 6);
  const std::vector<float> before = other.EvaluatedPolicy();
  const Status s = other.LoadState(state);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("sac.policy_average_tau"), std::string::npos) << s.message();
  EXPECT_EQ(other.EvaluatedPolicy(), before);
  EXPECT_EQ(other.updates(), 0);
}

TEST(SacAgentStateTest, AnotherArchitecturesStateIsRefusedAndNothingChanges) {
  SacAgent small(Spec(), SacOptions{}, 1);
  checkpoint::Payload state;
  small.SaveState(&state);
  policy::PolicySpec wider = Spec();
  wider.hidden_dim = 32;
  SacAgent other(wider, SacOptions{}, 2);
  checkpoint::Payload before;
  other.SaveState(&before);
  const Status s = other.LoadState(state);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("different architecture"), std::string::npos) << s.message();
  checkpoint::Payload after;
  other.SaveState(&after);
  EXPECT_EQ(before.SerializeAsString(), after.SerializeAsString());
}

}  // namespace
}  // namespace cfsnav::learner::sac
