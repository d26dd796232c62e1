// Causal Feature Selection (the paper's module): a trainable w in R^C, a small MLP
// (Linear(C, H) -> ReLU -> Linear(H, C)), w_hat = ReLU(MLP(w)), and the mask
//   m = w_hat^2 / (w_hat^2 + eps),
// exactly 0 where w_hat = 0 and within eps / w_hat^2 of 1 elsewhere; x' = x * m per channel.
// The mask does not depend on the input: it is computed once per forward pass (MaskCache) and
// trained end to end by whatever loss flows through x' (the actor loss J(pi)).
// Forward is const and thread-safe; Backward accumulates gradients (one thread at a time).
#pragma once

#include <random>
#include <string>

#include "common/nn/linear.h"

namespace cfsnav::policy {

using nn::Scalar;

struct CfsMaskCache {
  nn::Mat w;       // [1, C], the trainable weight as a batch of one
  nn::Mat hidden;  // post-ReLU MLP hidden layer
  nn::Mat w_hat;   // ReLU(MLP(w))
  nn::Mat mask;    // [1, C]
};

class CfsMask {
 public:
  // all_open_start: Init opens every channel (w_hat >= 10 sqrt(eps)) by raising the MLP's last
  // bias where it has to; otherwise the initialisation's random selection stands.
  CfsMask(std::string name, int channels, int mlp_hidden, Scalar eps, Scalar init_weight, bool all_open_start = false);

  void ComputeMask(CfsMaskCache* cache) const;
  // x' = x * mask, row by row.
  void Apply(const CfsMaskCache& cache, const nn::Mat& x, nn::Mat* out) const;
  // dL/dx' -> accumulates dL/d(w, MLP); writes dL/dx when dx is not null.
  void Backward(const CfsMaskCache& cache, const nn::Mat& x, const nn::Mat& d_out, nn::Mat* dx);

  // Fraction of channels whose mask is exactly zero (the paper's mask figure).
  static Scalar ZeroFraction(const CfsMaskCache& cache);

  void Init(std::mt19937_64* rng);
  nn::ParameterList Parameters();
  int channels() const { return static_cast<int>(weight_.value.cols()); }

 private:
  Scalar eps_;
  Scalar init_weight_;
  bool all_open_start_;
  nn::Parameter weight_;
  nn::Linear fc1_;
  nn::Linear fc2_;
};

}  // namespace cfsnav::policy
