// The RAE decoder, the mirror of the pixel encoder: latent -> Linear -> ReLU -> the trunk's
// last feature map -> (num_layers - 1) stride-1 transposed convs with ReLU -> one stride-2
// transposed conv back to k frames of H x W (NHWC, no activation: it regresses the
// preprocessed frames). Forward is const; Backward accumulates gradients (trainer thread).
#pragma once

#include <random>
#include <vector>

#include "common/nn/conv_transpose2d.h"
#include "common/nn/linear.h"
#include "common/policy/policy_spec.h"

namespace cfsnav::learner::sac {

struct DecoderActivations {
  nn::Mat fc;                    // post-ReLU
  std::vector<nn::Mat> deconvs;  // output of each transposed conv (post-ReLU but the last)
  const nn::Mat& reconstruction() const { return deconvs.back(); }
};

class Decoder {
 public:
  // feature_shape: the conv trunk's output map.
  Decoder(const policy::PolicySpec& spec, nn::ImageShape feature_shape);

  void Forward(const nn::Mat& latent, DecoderActivations* acts) const;
  void Backward(const nn::Mat& latent, const DecoderActivations& acts, const nn::Mat& d_reconstruction,
                nn::Mat* d_latent);

  void Init(std::mt19937_64* rng);
  nn::ParameterList Parameters();
  nn::ImageShape output_shape() const { return shapes_.back(); }

 private:
  nn::Linear fc_;
  std::vector<nn::ConvTranspose2d> deconvs_;
  std::vector<nn::ImageShape> shapes_;  // input of deconv i is shapes_[i]
};

}  // namespace cfsnav::learner::sac
