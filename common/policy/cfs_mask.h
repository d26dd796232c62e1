// Causal Feature Selection (the paper's module): a trainable w in R^C, a small MLP
// (Linear(C, H) -> ReLU -> Linear(H, C)) giving h = MLP(w), and a gate per channel, x' = x * m.
// The paper's gate (CfsGate::kPaper): w_hat = ReLU(h),
//   m = w_hat^2 / (w_hat^2 + eps),
// exactly 0 where w_hat = 0 and within eps / w_hat^2 of 1 elsewhere. The variants beyond the
// paper (config.proto, CfsConfig.Gate): the same mask with a straight-through gradient, and a
// hard-concrete (L0) gate on log alpha = h with a sparsity penalty and its schedule (CfsL0WeightAt);
// and, for the first two, an eps schedule (CfsEpsAt).
// The mask does not depend on the input: it is computed once per forward pass (CfsMaskCache) and
// trained end to end by whatever loss flows through x' (the actor loss J(pi)).
// ComputeMask is const and thread-safe; Backward accumulates gradients and records the
// diagnostics (one thread at a time); SetUpdate must not run concurrently with ComputeMask.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "common/nn/linear.h"
#include "common/policy/policy_spec.h"

namespace cfsnav::policy {

using nn::Scalar;

// eps of the schedule at `update`: log-linear from spec.eps_start at 0 to spec.eps at
// spec.eps_anneal_updates, spec.eps after; spec.eps throughout without a schedule.
Scalar CfsEpsAt(const CfsSpec& spec, int64_t update);
// The L0 penalty's weight at `update`: linear from 0 at 0 to spec.l0_weight at
// spec.l0_anneal_updates, spec.l0_weight after; spec.l0_weight throughout without a schedule.
Scalar CfsL0WeightAt(const CfsSpec& spec, int64_t update);

struct CfsMaskCache {
  nn::Mat w;       // [1, C], the trainable weight as a batch of one
  nn::Mat hidden;  // post-ReLU MLP hidden layer
  nn::Mat h;       // MLP(w): the gate's pre-activation (log alpha for the hard-concrete gate)
  // What the diagnostics call the gate's value: w_hat = ReLU(h) (paper, straight-through), or
  // log alpha = h (hard concrete).
  nn::Mat gate;
  nn::Mat slope;  // dm/dh per channel as Backward uses it (the surrogate for straight-through)
  nn::Mat mask;   // [1, C]
};

// One module's learning dynamics (issue 18's diagnostics), from its latest forward and backward.
struct CfsMaskStats {
  const char* name = "";
  float zero_fraction = 0;                         // channels with m exactly 0 (the paper's figure)
  float gate_p10 = 0, gate_p50 = 0, gate_p90 = 0;  // quantiles of the gate's value over channels
  // Channels whose dL/dh from the loss through x' (the L0 penalty's left out) is above 1e-6 in
  // magnitude at the latest Backward: the ones that can still move.
  float grad_fraction = 0;
  int opened = 0, closed = 0;  // channels open now and closed at Init, and the reverse
  std::vector<float> mask;     // m per channel (the mask image's column)
};

class CfsMask {
 public:
  // The hard-concrete gate's constants (Louizos et al., 2018): temperature and stretch.
  static constexpr Scalar kConcreteBeta = Scalar(2.0 / 3.0);
  static constexpr Scalar kConcreteGamma = Scalar(-0.1);
  static constexpr Scalar kConcreteZeta = Scalar(1.1);

  // spec.all_open_start: Init opens every channel (paper and straight-through: w_hat >=
  // 10 sqrt(eps); hard concrete: m = 1 with log alpha >= 3) by raising the MLP's last bias where
  // it has to; otherwise the initialisation's random selection stands.
  CfsMask(std::string name, int channels, const CfsSpec& spec);

  // gate_rng: the hard-concrete gate's noise (one uniform per channel) when not null; null, or
  // another gate, gives the deterministic mask.
  void ComputeMask(CfsMaskCache* cache, std::mt19937_64* gate_rng = nullptr) const;
  // x' = x * mask, row by row.
  void Apply(const CfsMaskCache& cache, const nn::Mat& x, nn::Mat* out) const;
  // dL/dx' -> accumulates dL/d(w, MLP), the L0 penalty's gradient included (SparsityPenalty);
  // writes dL/dx when dx is not null.
  void Backward(const CfsMaskCache& cache, const nn::Mat& x, const nn::Mat& d_out, nn::Mat* dx);
  // The L0 weight (its schedule's value at SetUpdate's update) x the mean over channels of
  // P(m > 0) under the hard-concrete noise; 0 for the other gates.
  Scalar SparsityPenalty(const CfsMaskCache& cache) const;

  // The eps and L0 schedules' values for the coming forwards and backwards (the learner's update
  // count).
  void SetUpdate(int64_t update) {
    eps_ = CfsEpsAt(spec_, update);
    l0_weight_ = CfsL0WeightAt(spec_, update);
  }
  Scalar eps() const { return eps_; }

  // Fraction of channels whose mask is exactly zero (the paper's mask figure).
  static Scalar ZeroFraction(const CfsMaskCache& cache);
  CfsMaskStats Stats(const char* name, const CfsMaskCache& cache) const;

  void Init(std::mt19937_64* rng);
  nn::ParameterList Parameters();
  int channels() const { return static_cast<int>(weight_.value.cols()); }

 private:
  CfsSpec spec_;
  Scalar eps_;
  Scalar l0_weight_;
  nn::Parameter weight_;
  nn::Linear fc1_;
  nn::Linear fc2_;
  std::vector<char> open_at_init_;  // m > 0 after Init, per channel
  nn::Mat last_data_gradient_;      // dL/dh through x' at the latest Backward
};

}  // namespace cfsnav::policy
