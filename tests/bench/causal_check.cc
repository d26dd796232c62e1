// cfsnav-causal-check: the paper's claim in miniature, reported whatever it shows.
//
// One-step episodes. The actor's input is [z (image latent), c, s1, s2, 0, 0, 0]: the image is
// uninformative noise, c in [-0.8, 0.8] is the cause of the right action (reward 1 - |a0 - c|),
// and s1, s2 are spurious correlates of two strengths: s1 = c + N(0, 0.05) and s2 = c +
// N(0, 0.2) in training, both independent of c at test. A CFS module sits on the actor input
// (channels 16 = c, 17 = s1, 18 = s2), another after the first hidden layer. For CFS off and for
// each mask variant (the paper's, an all-open start, an eps schedule, straight-through, hard
// concrete with and without an L0 schedule), over --seeds seeds, it prints per variant: the
// share of seeds that select (c open, m > 0.5, and both correlates closed, m < 0.05), the mean
// masks, the mean greedy reward in training conditions and at test (the correlates randomised)
// with 95 % t intervals over seeds; with --per-seed also each seed's row.
//
//   build/bin/cfsnav-causal-check [--seeds N] [--updates N] [--per-seed] [--only NAME-PART]
#include <algorithm>
#include <array>
#include <cstdio>
#include <iostream>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "common/stats/intervals.h"
#include "common/util/flags.h"
#include "common/util/memory.h"
#include "learner/sac/sac_agent.h"

namespace {

using namespace cfsnav;

constexpr int kSize = 20;
constexpr int kLatent = 16;
constexpr int kCause = kLatent, kStrong = kLatent + 1, kWeak = kLatent + 2;  // input mask channels
constexpr float kStrongNoise = 0.05f, kWeakNoise = 0.2f;

struct Variant {
  const char* name;
  bool cfs = true;
  float eps = 1e-8f;
  policy::CfsGate gate = policy::CfsGate::kPaper;
  bool all_open = false;
  float eps_start = 0;  // the schedule: eps_start -> eps over the first two thirds of the updates
  float l0_weight = 0;
  bool l0_ramp = false;  // the L0 schedule: 0 -> l0_weight over the first two thirds of the updates
};

struct Outcome {
  double init_c = 0, init_s1 = 0, init_s2 = 0, mask_c = 0, mask_s1 = 0, mask_s2 = 0, latent_zero = 0, train_reward = 0,
         test_reward = 0;
  bool selects() const { return mask_c > 0.5 && mask_s1 < 0.05 && mask_s2 < 0.05; }
};

policy::PolicySpec Spec(const Variant& v, int updates) {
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
  s.cfs.gate = v.gate;
  s.cfs.all_open_start = v.all_open;
  const int schedule_updates = std::max(1, 2 * updates / 3);  // both schedules' length
  s.cfs.eps_start = v.eps_start;
  s.cfs.eps_anneal_updates = v.eps_start > 0 ? schedule_updates : 0;
  s.cfs.l0_weight = v.l0_weight;
  s.cfs.l0_anneal_updates = v.l0_ramp ? schedule_updates : 0;
  return s;
}

struct Episodes {
  nn::Mat frames, vec;
  std::vector<float> cause;
};

Episodes Draw(int n, bool test, std::mt19937_64* rng) {
  std::uniform_real_distribution<float> pos(-0.8f, 0.8f), pixel(0.0f, 1.0f);
  std::normal_distribution<float> strong(0.0f, kStrongNoise), weak(0.0f, kWeakNoise);
  Episodes e;
  e.frames.resize(n, kSize * kSize);
  e.vec = nn::Mat::Zero(n, policy::kVectorObsDim);
  for (int i = 0; i < n; ++i) {
    for (int p = 0; p < kSize * kSize; ++p) e.frames(i, p) = pixel(*rng);
    const float c = pos(*rng);
    e.cause.push_back(c);
    e.vec(i, 0) = c;
    e.vec(i, 1) = test ? pos(*rng) : c + strong(*rng);
    e.vec(i, 2) = test ? pos(*rng) : c + weak(*rng);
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
  learner::sac::SacAgent agent(Spec(v, updates), learner::sac::SacOptions{.batch_size = 32}, seed);
  std::mt19937_64 rng(seed + 1000);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  std::uniform_real_distribution<float> uniform(-1.0f, 1.0f);
  Outcome o;
  if (v.cfs) {  // the mask before any update
    policy::GaussianActorActivations acts;
    std::mt19937_64 probe_rng(seed + 3000);
    GreedyReward(&agent, Draw(1, false, &probe_rng), &acts);
    o.init_c = acts.input_mask.mask(0, kCause);
    o.init_s1 = acts.input_mask.mask(0, kStrong);
    o.init_s2 = acts.input_mask.mask(0, kWeak);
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
    o.mask_c = m(0, kCause);
    o.mask_s1 = m(0, kStrong);
    o.mask_s2 = m(0, kWeak);
    o.latent_zero = static_cast<double>((m.leftCols(kLatent).array() == 0).count()) / kLatent;
  } else {
    o.init_c = o.init_s1 = o.init_s2 = o.mask_c = o.mask_s1 = o.mask_s2 = 1;
  }
  return o;
}

std::string WithInterval(const std::vector<double>& samples) {
  const stats::MeanInterval m = stats::MeanWithInterval(samples);
  char text[64];
  std::snprintf(text, sizeof text, "%.3f [%.3f, %.3f]", m.mean, m.low, m.high);
  return text;
}

double Mean(const std::vector<double>& v) { return stats::MeanWithInterval(v).mean; }

}  // namespace

int main(int argc, char** argv) {
  KeepFreedMemory();
  nn::SetThreads(1);
  FlagParser flags("cfsnav-causal-check", "CFS on a cause vs two spurious correlates, in miniature.");
  int64_t seeds = 10, updates = 1500;
  bool per_seed = false;
  flags.AddInt("seeds", &seeds, {1, 1000}, "seeds per variant (default 10)");
  flags.AddInt("updates", &updates, {1, 10000000}, "updates per run (default 1500)");
  flags.AddBool("per-seed", &per_seed, "also print each seed's row");
  std::string only;
  flags.AddString("only", &only, "run only the variants whose name contains this (default all)");
  if (Status s = flags.Parse(argc, argv); !s.ok() || flags.help_requested()) {
    std::cerr << (s.ok() ? flags.Usage() : s.message() + "\n");
    return s.ok() ? 0 : 2;
  }
  using policy::CfsGate;
  const Variant variants[] = {
      {.name = "CFS off (SAC+RAE)", .cfs = false},
      {.name = "paper, eps 1e-8"},
      {.name = "paper, eps 1e-2", .eps = 1e-2f},
      {.name = "paper, all open", .all_open = true},
      {.name = "eps 1e-2 -> 1e-8", .eps_start = 1e-2f},
      {.name = "eps 1e-2 -> 1e-8, all open", .all_open = true, .eps_start = 1e-2f},
      {.name = "straight-through", .gate = CfsGate::kStraightThrough},
      {.name = "straight-through, all open", .gate = CfsGate::kStraightThrough, .all_open = true},
      {.name = "hard concrete, L0 0", .gate = CfsGate::kHardConcrete},
      {.name = "hard concrete, L0 0.01", .gate = CfsGate::kHardConcrete, .l0_weight = 0.01f},
      {.name = "hard concrete, L0 0.01, all open",
       .gate = CfsGate::kHardConcrete,
       .all_open = true,
       .l0_weight = 0.01f},
      {.name = "hard concrete, L0 0.1, all open", .gate = CfsGate::kHardConcrete, .all_open = true, .l0_weight = 0.1f},
      {.name = "hard concrete, L0 0.3, all open", .gate = CfsGate::kHardConcrete, .all_open = true, .l0_weight = 0.3f},
      {.name = "hard concrete, L0 1, all open", .gate = CfsGate::kHardConcrete, .all_open = true, .l0_weight = 1.0f},
      {.name = "hard concrete, L0 3, all open", .gate = CfsGate::kHardConcrete, .all_open = true, .l0_weight = 3.0f},
      {.name = "hard concrete, L0 10, all open", .gate = CfsGate::kHardConcrete, .all_open = true, .l0_weight = 10.0f},
      {.name = "hard concrete, L0 0 -> 1, all open",
       .gate = CfsGate::kHardConcrete,
       .all_open = true,
       .l0_weight = 1.0f,
       .l0_ramp = true},
      {.name = "hard concrete, L0 0 -> 3, all open",
       .gate = CfsGate::kHardConcrete,
       .all_open = true,
       .l0_weight = 3.0f,
       .l0_ramp = true},
      {.name = "hard concrete, L0 0 -> 10, all open",
       .gate = CfsGate::kHardConcrete,
       .all_open = true,
       .l0_weight = 10.0f,
       .l0_ramp = true},
  };
  std::printf(
      "| variant | selects (seeds) | mask c | mask s1 | mask s2 | zero frac. latent | reward train | reward test "
      "(95 %% CI) |\n|---|---|---|---|---|---|---|---|\n");
  std::fflush(stdout);
  std::vector<std::string> seed_rows;
  for (const Variant& v : variants) {
    if (std::string_view(v.name).find(only) == std::string_view::npos) continue;
    std::vector<double> c, s1, s2, latent, train, test;
    int selecting = 0;
    for (int64_t k = 0; k < seeds; ++k) {
      const Outcome o = Run(v, static_cast<uint64_t>(k + 1), static_cast<int>(updates));
      c.push_back(o.mask_c);
      s1.push_back(o.mask_s1);
      s2.push_back(o.mask_s2);
      latent.push_back(o.latent_zero);
      train.push_back(o.train_reward);
      test.push_back(o.test_reward);
      selecting += o.selects();
      char row[256];
      std::snprintf(row, sizeof row, "| %s | %ld | %.3g -> %.3g | %.3g -> %.3g | %.3g -> %.3g | %.2f | %.3f | %.3f |",
                    v.name, static_cast<long>(k + 1), o.init_c, o.mask_c, o.init_s1, o.mask_s1, o.init_s2, o.mask_s2,
                    o.latent_zero, o.train_reward, o.test_reward);
      seed_rows.push_back(row);
    }
    std::printf("| %s | %d / %ld | %.3f | %.3f | %.3f | %.2f | %s | %s |\n", v.name, selecting,
                static_cast<long>(seeds), Mean(c), Mean(s1), Mean(s2), Mean(latent), WithInterval(train).c_str(),
                WithInterval(test).c_str());
    std::fflush(stdout);
  }
  if (per_seed) {
    std::printf(
        "\n| variant | seed | mask c (init -> end) | mask s1 | mask s2 | zero frac. latent | reward train | reward "
        "test "
        "|\n|---|---|---|---|---|---|---|---|\n");
    for (const std::string& row : seed_rows) std::printf("%s\n", row.c_str());
  }
  return 0;
}
