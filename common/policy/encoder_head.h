// The dense end of the pixel encoder: flat conv features -> Linear -> LayerNorm -> tanh, the
// latent z. The critic and the actor each own one on the shared conv trunk (SAC-AE).
// Forward is const and thread-safe; Backward accumulates gradients (one thread at a time).
#pragma once

#include <random>
#include <string>

#include "common/nn/layer_norm.h"
#include "common/nn/linear.h"

namespace cfsnav::policy {

struct EncoderHeadActivations {
  nn::Mat fc;
  nn::LayerNormCache ln;
  nn::Mat latent;  // tanh output
};

class EncoderHead {
 public:
  // `precision`: the linear layer's (nn/bf16.h), resolved by ChoosePrecision.
  EncoderHead(std::string name, int feature_size, int latent_dim, nn::Precision precision = nn::Precision::kFp32);

  void Forward(const nn::Mat& features, EncoderHeadActivations* acts) const;
  // Writes dL/d(features) when d_features is not null.
  void Backward(const nn::Mat& features, const EncoderHeadActivations& acts, const nn::Mat& d_latent,
                nn::Mat* d_features);

  void Init(std::mt19937_64* rng);
  nn::ParameterList Parameters();

 private:
  nn::Linear fc_;
  nn::LayerNorm ln_;
};

}  // namespace cfsnav::policy
