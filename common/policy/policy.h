// The policy as an actor process holds it: its own copy of the conv trunk and the actor,
// filled from the learner's broadcast. Parameters() is the broadcast order, the same list the
// learner builds from its (critic-shared) trunk and actor via PolicyParameters(), so the
// fingerprints match by construction.
// Act() is const and may run on several threads; LoadFlat() must not run concurrently with it.
#pragma once

#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include "common/policy/conv_trunk.h"
#include "common/policy/gaussian_actor.h"
#include "common/util/status.h"

namespace cfsnav::policy {

// The broadcast list: trunk parameters, then the actor's.
nn::ParameterList PolicyParameters(ConvTrunk* trunk, GaussianActor* actor);

class Policy {
 public:
  explicit Policy(const PolicySpec& spec);

  void Init(uint64_t seed);
  // frames: [N, k*H*W] NCHW in [0, 1]; vec: [N, 6]. actions: [N, 3] in [-1, 1]; the mean action
  // when deterministic, else a sample drawn with rng.
  void Act(const nn::Mat& frames, const nn::Mat& vec, bool deterministic, std::mt19937_64* rng, nn::Mat* actions) const;
  // Act() on a swarm's observations as the simulator lays them out, UAV after UAV: `frames`
  // holds `uavs` stacked frames, `vector_obs` kVectorObsDim values per UAV; `actions` becomes
  // kActionDim values per UAV. The one inference call of the actor loop and of evaluation.
  void ActOnSwarm(std::span<const float> frames, std::span<const float> vector_obs, int uavs, bool deterministic,
                  std::mt19937_64* rng, std::vector<float>* actions) const;

  // Weights in broadcast order, taken from the learner after `learner_step` updates (what an
  // eps schedule of the CFS masks follows: CfsEpsAt).
  Status LoadFlat(std::span<const float> flat, uint64_t fingerprint, int64_t learner_step);
  nn::ParameterList Parameters() { return PolicyParameters(&trunk_, &actor_); }
  uint64_t fingerprint() { return nn::Fingerprint(Parameters()); }
  const PolicySpec& spec() const { return spec_; }
  // The actor's CFS masks as the deterministic policy applies them (an export folds them in).
  CfsMasks DeterministicMasks() const { return actor_.DeterministicMasks(); }
  // The conv trunk's output (the encoder head's input), NHWC: an export reorders for NCHW.
  nn::ImageShape feature_shape() const { return trunk_.output_shape(); }

 private:
  PolicySpec spec_;
  ConvTrunk trunk_;
  GaussianActor actor_;
};

}  // namespace cfsnav::policy
