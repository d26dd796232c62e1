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
