// A random SAC batch of a given network shape: frames on the 8-bit grid in [0, 1], vectors
// and actions in [-1, 1], seeded. Shared by the SAC tests and the learner benchmark.
#pragma once

#include <cstdint>
#include <random>

#include "common/policy/policy_spec.h"
#include "learner/sac/batch.h"

namespace cfsnav::testing {

inline learner::sac::Batch RandomBatch(const policy::PolicySpec& s, int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f), symmetric(-1.0f, 1.0f);
  const auto fill = [&](int rows, int cols, auto& dist, bool bytes) {
    nn::Mat m(rows, cols);
    for (Eigen::Index i = 0; i < m.size(); ++i) {
      const float v = dist(rng);
      m.data()[i] = bytes ? std::round(v * 255.0f) / 255.0f : v;
    }
    return m;
  };
  learner::sac::Batch b;
  const int pixels = static_cast<int>(s.observation.StackValues());
  b.frames = fill(n, pixels, unit, true);
  b.next_frames = fill(n, pixels, unit, true);
  b.vec = fill(n, policy::kVectorObsDim, symmetric, false);
  b.next_vec = fill(n, policy::kVectorObsDim, symmetric, false);
  b.action = fill(n, policy::kActionDim, symmetric, false);
  b.reward = fill(n, 1, symmetric, false);
  b.not_done = nn::Mat::Ones(n, 1);
  b.not_done(0, 0) = 0;
  return b;
}

}  // namespace cfsnav::testing
