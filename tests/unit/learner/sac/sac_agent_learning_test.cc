// The whole SAC+RAE+CFS agent learns a small seeded image task, in float32 as it trains.
//
// Task (a one-step episode): a depth image of 2 stacked frames shows a near vertical bar (the
// goal marker) at a random horizontal position x in [-0.8, 0.8] on a far background; the
// vector observation carries nothing. Reward 1 - |a0 - x|: steer toward where the image says
// the goal is. Acting randomly scores ~0.5, ignoring the image (a0 = 0) ~0.6, the best 1.
#include <gtest/gtest.h>

#include <vector>

#include "learner/sac/sac_agent.h"

namespace cfsnav::learner::sac {
namespace {

constexpr int kSize = 24;
constexpr int kFrames = 2;

policy::PolicySpec TaskSpec() {
  policy::PolicySpec s;
  s.observation = {.frames = kFrames, .height = kSize, .width = kSize, .depth_bits = 8};
  s.num_filters = 8;
  s.latent_dim = 16;
  s.hidden_dim = 64;
  s.cfs.mlp_hidden = 16;
  return s;
}

// Depth in [0, 1]: background 0.9, the bar 0.2, three pixels wide, at column of x.
nn::RowVec DepthImage(float x) {
  nn::RowVec img = nn::RowVec::Constant(kFrames * kSize * kSize, 0.9f);
  const int centre = static_cast<int>(std::lround((x + 1.0f) * 0.5f * (kSize - 1)));
  for (int f = 0; f < kFrames; ++f) {
    for (int y = 4; y < kSize - 4; ++y) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int col = std::clamp(centre + dx, 0, kSize - 1);
        img(f * kSize * kSize + y * kSize + col) = 0.2f;
      }
    }
  }
  return img;
}

double MeanGreedyReward(const SacAgent& agent_const, int episodes, uint64_t seed) {
  auto& agent = const_cast<SacAgent&>(agent_const);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> pos(-0.8f, 0.8f);
  nn::Mat frames(episodes, kFrames * kSize * kSize);
  std::vector<float> xs(episodes);
  for (int i = 0; i < episodes; ++i) {
    xs[i] = pos(rng);
    frames.row(i) = DepthImage(xs[i]);
  }
  policy::ConvTrunkActivations conv;
  agent.trunk().Forward(frames, &conv);
  policy::GaussianActorActivations acts;
  agent.actor().Forward(conv.features(), nn::Mat::Zero(episodes, policy::kVectorObsDim), nullptr, &acts);
  double total = 0;
  for (int i = 0; i < episodes; ++i) total += 1.0 - std::abs(acts.pi_tanh(i, 0) - xs[i]);
  return total / episodes;
}

// Exact SAC-AE and the fused encoder update (sac.fused_encoder_update) must both learn it.
class SacAgentLearningTest : public ::testing::TestWithParam<bool> {};

TEST_P(SacAgentLearningTest, LearnsToSteerTowardTheGoalSeenInTheImage) {
  nn::SetThreads(1);
  const auto spec = TaskSpec();
  SacAgent agent(spec, SacOptions{.batch_size = 32, .fused_encoder_update = GetParam()}, 7);
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<float> pos(-0.8f, 0.8f), uniform(-1.0f, 1.0f);
  std::normal_distribution<float> normal(0.0f, 1.0f);

  // Replay of one-step episodes.
  std::vector<nn::RowVec> images;
  std::vector<std::array<float, policy::kActionDim>> actions;
  std::vector<float> rewards;
  const double before = MeanGreedyReward(agent, 200, 100);

  constexpr int kWarmup = 200, kUpdates = 800, kBatch = 32;
  for (int step = 0; step < kWarmup + kUpdates; ++step) {
    const float x = pos(rng);
    nn::Mat frame = DepthImage(x);
    std::array<float, policy::kActionDim> a{};
    if (step < kWarmup) {
      for (auto& v : a) v = uniform(rng);
    } else {
      policy::ConvTrunkActivations conv;
      agent.trunk().Forward(frame, &conv);
      policy::GaussianActorActivations acts;
      nn::Mat noise(1, policy::kActionDim);
      for (int k = 0; k < policy::kActionDim; ++k) noise(0, k) = normal(rng);
      agent.actor().Forward(conv.features(), nn::Mat::Zero(1, policy::kVectorObsDim), &noise, &acts);
      for (int k = 0; k < policy::kActionDim; ++k) a[k] = acts.pi_tanh(0, k);
    }
    images.push_back(frame);
    actions.push_back(a);
    rewards.push_back(1.0f - std::abs(a[0] - x));
    if (step < kWarmup) continue;
    Batch b;
    b.frames.resize(kBatch, frame.cols());
    b.action.resize(kBatch, policy::kActionDim);
    b.reward.resize(kBatch, 1);
    std::uniform_int_distribution<std::size_t> pick(0, images.size() - 1);
    for (int i = 0; i < kBatch; ++i) {
      const std::size_t j = pick(rng);
      b.frames.row(i) = images[j];
      for (int k = 0; k < policy::kActionDim; ++k) b.action(i, k) = actions[j][k];
      b.reward(i, 0) = rewards[j];
    }
    b.vec = nn::Mat::Zero(kBatch, policy::kVectorObsDim);
    b.next_vec = b.vec;
    b.next_frames = b.frames;  // terminal: the next state does not matter
    b.not_done = nn::Mat::Zero(kBatch, 1);
    agent.Update(b);
  }
  const double after = MeanGreedyReward(agent, 200, 100);
  std::printf("greedy reward before %.3f, after %d updates: %.3f\n", before, kUpdates, after);
  // Stated margin: at least +0.2 over the untrained policy and above the 0.6 that ignoring the
  // image earns; measured here 0.59 -> 0.96 (exact) and 0.59 -> 0.96 (fused).
  EXPECT_GT(after, before + 0.2);
  EXPECT_GT(after, 0.8);
}

INSTANTIATE_TEST_SUITE_P(ExactAndFused, SacAgentLearningTest, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& info) {
                           return std::string(info.param ? "Fused" : "Exact");
                         });

}  // namespace
}  // namespace cfsnav::learner::sac
