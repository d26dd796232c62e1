// Adam (torch semantics, bias-corrected) over a fixed list of parameters, with optional L2
// weight decay folded into the gradient (torch's `weight_decay`, what SAC-AE's decoder uses) or
// decoupled (AdamW). Owns the moment estimates; the parameters belong to their layers.
// Not thread-safe: only the trainer thread calls Step().
#pragma once

#include <cstdint>
#include <vector>

#include "common/nn/parameter.h"

namespace cfsnav::nn {

struct AdamOptions {
  float lr = Scalar(1e-3);
  float beta1 = Scalar(0.9);
  float beta2 = Scalar(0.999);
  float eps = Scalar(1e-8);
  float weight_decay = Scalar(0.0);
  bool decoupled_weight_decay = false;
};

class Adam {
 public:
  Adam(ParameterList params, AdamOptions options);

  // One update from the parameters' current gradients (which it leaves as they are).
  void Step();

  int64_t steps() const { return steps_; }
  const AdamOptions& options() const { return options_; }
  // First and second moments, parameter by parameter (for checkpoints).
  std::vector<Mat>& first_moments() { return m_; }
  std::vector<Mat>& second_moments() { return v_; }
  void set_steps(int64_t steps) { steps_ = steps; }
  // For a learning-rate schedule: the rate of the next steps.
  void set_lr(float lr) { options_.lr = lr; }
  const ParameterList& parameters() const { return params_; }

 private:
  ParameterList params_;
  AdamOptions options_;
  std::vector<Mat> m_, v_;
  int64_t steps_ = 0;
};

}  // namespace cfsnav::nn
