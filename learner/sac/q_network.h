// One Q function of the double-Q critic: [latent, vector obs, action] -> hidden -> ReLU ->
// hidden -> ReLU -> 1. Forward is const and thread-safe; Backward accumulates gradients
// (only the trainer thread calls it).
#pragma once

#include <random>
#include <string>

#include "common/nn/linear.h"

namespace cfsnav::learner::sac {

struct QActivations {
  nn::Mat hidden1, hidden2, q;
};

class QNetwork {
 public:
  // `precision`: the layers' (nn/bf16.h), resolved by ChoosePrecision.
  QNetwork(std::string name, int input_dim, int hidden_dim, nn::Precision precision = nn::Precision::kFp32);

  void Forward(const nn::Mat& input, QActivations* acts) const;
  // dq: [N, 1]. Writes dL/d(input) when d_input is not null.
  void Backward(const nn::Mat& input, const QActivations& acts, const nn::Mat& dq, nn::Mat* d_input);

  void Init(std::mt19937_64* rng);
  nn::ParameterList Parameters();

 private:
  nn::Linear fc1_, fc2_, fc3_;
};

}  // namespace cfsnav::learner::sac
