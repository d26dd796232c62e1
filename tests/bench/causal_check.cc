// cfsnav-causal-check: the paper's claim in miniature, reported whatever it shows.
//
// One-step episodes. The actor's input is [z (image latent), c, s, 0, 0, 0, 0]: the image is
// uninformative noise, c in [-0.8, 0.8] is the cause of the right action (reward 1 - |a0 - c|),
// and s is a spurious correlate: s = c + N(0, 0.05) in training, independent of c at test.
// A CFS module sits on the actor input (channels 50 = c, 51 = s), another after the first
// hidden layer. For CFS off, on with the paper's eps = 1e-8, and on with eps = 1e-2, over
// several seeds, it prints: the input mask on c and on s (before and after training), the zero fraction of the input
// mask over the latent and the empty channels, and the greedy reward in training conditions and at test (s randomised).
//
//   build/bin/cfsnav-causal-check [--seeds N] [--updates N]
#include <cstdio>
#include <iostream>
#include <vector>

#include "common/util/flags.h"
#include "common/util/memory.h"
#include "learner/sac/sac_agent.h"

namespace {

using namespace cfsnav;

constexpr int kSize = 20;
constexpr int kLatent = 16;

struct Variant {
  const char* name;
  bool cfs;
  float eps;
};

struct Outcome {
  double init_c = 0, init_s = 0, mask_c = 0, mask_s = 0, latent_zero = 0, empty_zero = 0, train_reward = 0,
         test_reward = 0;
};

policy::PolicySpec Spec(const Variant& v) {
  policy::PolicySpec s;
  s.observation = {.frames = 1, .height = kSize, .width = kSize, .depth_bits = 8};
  s.num_filters = 8;
  s.latent_dim = kLatent;
  s.hidden_dim = 64;
  s.cfs.enabled = v.cfs;
  s.cfs.eps = v.eps;
  s.cfs.mlp_hidden = 16;
  s.cfs.on_visual_latent = false;
  s.cfs.on_actor_input = true;
  s.cfs.on_hidden1 = true;
  return s;
}

struct Episodes {
  nn::Mat frames, vec;
  std::vector<float> cause;
};

Episodes Draw(int n, bool test, std::mt19937_64* rng) {
  std::uniform_real_distribution<float> pos(-0.8f, 0.8f), pixel(0.0f, 1.0f);
  std::normal_distribution<float> jitter(0.0f, 0.05f);
  Episodes e;
  e.frames.resize(n, kSize * kSize);
  e.vec = nn::Mat::Zero(n, policy::kVectorObsDim);
  for (int i = 0; i < n; ++i) {
    for (int p = 0; p < kSize * kSize; ++p) e.frames(i, p) = pixel(*rng);
    const float c = pos(*rng);
    e.cause.push_back(c);
    e.vec(i, 0) = c;
    e.vec(i, 1) = test ? pos(*rng) : c + jitter(*rng);
  }
  return e;
}

double GreedyReward(learner::sac::SacAgent* agent, const Episodes& e, policy::GaussianActorActivations* acts) {
  policy::ConvTrunkActivations conv;
  agent->trunk().Forward(e.frames, &conv);
  agent->actor().Forward(conv.features(), e.vec, nullptr, acts);
  double total = 0;
  for (std::size_t i = 0; i < e.cause.size(); ++i) total += 1.0 - std::abs(acts->pi_tanh(i, 0) - e.cause[i]);
  return total / static_cast<double>(e.cause.size());
}

Outcome Run(const Variant& v, uint64_t seed, int updates) {
  learner::sac::SacAgent agent(Spec(v), learner::sac::SacOptions{.batch_size = 32}, seed);
  std::mt19937_64 rng(seed + 1000);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  std::uniform_real_distribution<float> uniform(-1.0f, 1.0f);
  Outcome o;
  if (v.cfs) {  // the mask before any update
    policy::GaussianActorActivations acts;
    std::mt19937_64 probe_rng(seed + 3000);
    GreedyReward(&agent, Draw(1, false, &probe_rng), &acts);
    o.init_c = acts.input_mask.mask(0, kLatent);
    o.init_s = acts.input_mask.mask(0, kLatent + 1);
  }
  std::vector<nn::RowVec> frames, vecs;
  std::vector<std::array<float, 3>> actions;
  std::vector<float> rewards;
  const int warmup = 200;
  for (int step = 0; step < warmup + updates; ++step) {
    const Episodes e = Draw(1, false, &rng);
    std::array<float, 3> a{};
    if (step < warmup) {
      for (auto& x : a) x = uniform(rng);
    } else {
      policy::ConvTrunkActivations conv;
      agent.trunk().Forward(e.frames, &conv);
      policy::GaussianActorActivations acts;
      nn::Mat noise(1, 3);
      for (int k = 0; k < 3; ++k) noise(0, k) = normal(rng);
      agent.actor().Forward(conv.features(), e.vec, &noise, &acts);
      for (int k = 0; k < 3; ++k) a[k] = acts.pi_tanh(0, k);
    }
    frames.push_back(e.frames.row(0));
    vecs.push_back(e.vec.row(0));
    actions.push_back(a);
    rewards.push_back(1.0f - std::abs(a[0] - e.cause[0]));
    if (step < warmup) continue;
    learner::sac::Batch b;
    const int n = 32;
    b.frames.resize(n, kSize * kSize);
    b.vec.resize(n, policy::kVectorObsDim);
    b.action.resize(n, 3);
    b.reward.resize(n, 1);
    std::uniform_int_distribution<std::size_t> pick(0, frames.size() - 1);
    for (int i = 0; i < n; ++i) {
      const std::size_t j = pick(rng);
      b.frames.row(i) = frames[j];
      b.vec.row(i) = vecs[j];
      for (int k = 0; k < 3; ++k) b.action(i, k) = actions[j][k];
      b.reward(i, 0) = rewards[j];
    }
    b.next_frames = b.frames;
    b.next_vec = b.vec;
    b.not_done = nn::Mat::Zero(n, 1);
    agent.Update(b);
  }
  policy::GaussianActorActivations acts;
  std::mt19937_64 eval_rng(seed + 2000);
  o.train_reward = GreedyReward(&agent, Draw(500, false, &eval_rng), &acts);
  o.test_reward = GreedyReward(&agent, Draw(500, true, &eval_rng), &acts);
  if (v.cfs) {
    const nn::Mat& m = acts.input_mask.mask;
    o.mask_c = m(0, kLatent);
    o.mask_s = m(0, kLatent + 1);
    o.latent_zero = static_cast<double>((m.leftCols(kLatent).array() == 0).count()) / kLatent;
    o.empty_zero = static_cast<double>((m.rightCols(4).array() == 0).count()) / 4.0;
  } else {
    o.init_c = o.init_s = o.mask_c = o.mask_s = 1;
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  KeepFreedMemory();
  nn::SetThreads(1);
  FlagParser flags("cfsnav-causal-check", "CFS on a cause vs a spurious correlate, in miniature.");
  int64_t seeds = 5, updates = 1500;
  flags.AddInt("seeds", &seeds, {1, 1000}, "seeds per variant (default 5)");
  flags.AddInt("updates", &updates, {1, 10000000}, "updates per run (default 1500)");
  if (Status s = flags.Parse(argc, argv); !s.ok() || flags.help_requested()) {
    std::cerr << (s.ok() ? flags.Usage() : s.message() + "\n");
    return s.ok() ? 0 : 2;
  }
  const Variant variants[] = {
      {"CFS off (SAC+RAE)", false, 1e-8f}, {"CFS on, eps 1e-8", true, 1e-8f}, {"CFS on, eps 1e-2", true, 1e-2f}};
  std::printf(
      "| variant | seed | mask on c (init -> end) | mask on s (init -> end) | zero frac. latent | zero frac. empty | "
      "reward train | reward test |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (const Variant& v : variants) {
    Outcome mean;
    for (int64_t k = 0; k < seeds; ++k) {
      const Outcome o = Run(v, static_cast<uint64_t>(k + 1), static_cast<int>(updates));
      std::printf("| %s | %ld | %.3g -> %.3g | %.3g -> %.3g | %.2f | %.2f | %.3f | %.3f |\n", v.name,
                  static_cast<long>(k + 1), o.init_c, o.mask_c, o.init_s, o.mask_s, o.latent_zero, o.empty_zero,
                  o.train_reward, o.test_reward);
      std::fflush(stdout);
      mean.mask_c += o.mask_c / seeds;
      mean.mask_s += o.mask_s / seeds;
      mean.latent_zero += o.latent_zero / seeds;
      mean.empty_zero += o.empty_zero / seeds;
      mean.train_reward += o.train_reward / seeds;
      mean.test_reward += o.test_reward / seeds;
    }
    std::printf("| **%s mean** | | %.3g | %.3g | %.2f | %.2f | %.3f | %.3f |\n", v.name, mean.mask_c, mean.mask_s,
                mean.latent_zero, mean.empty_zero, mean.train_reward, mean.test_reward);
  }
  return 0;
}
