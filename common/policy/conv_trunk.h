// The convolutional part of the pixel encoder: k stacked depth frames (NCHW, values in [0, 1])
// -> num_layers 3x3 convs with num_filters channels, the first with stride 2, each followed by
// ReLU -> flat NHWC features. Shared by the critic and the actor (SAC-AE ties the actor's convs
// to the critic's); the target critic has its own copy.
// Forward is const and thread-safe; Backward accumulates gradients (one thread at a time).
#pragma once

#include <random>
#include <string>
#include <vector>

#include "common/nn/conv2d.h"

namespace cfsnav::policy {

struct ConvTrunkActivations {
  std::vector<nn::Mat> outputs;  // post-ReLU output of each conv; the last is the feature
  const nn::Mat& features() const { return outputs.back(); }
};

class ConvTrunk {
 public:
  // `precision`: the layers' (nn/bf16.h), resolved by ChoosePrecision; set here once.
  ConvTrunk(std::string name, int frames, int height, int width, int num_layers, int num_filters,
            nn::Precision precision = nn::Precision::kFp32);

  // frames: [N, k*H*W] NCHW in [0, 1].
  void Forward(const nn::Mat& frames, ConvTrunkActivations* acts) const;
  // d_features: dL/d(features). The input gets no gradient (it is data).
  void Backward(const nn::Mat& frames, const ConvTrunkActivations& acts, const nn::Mat& d_features);

  void Init(std::mt19937_64* rng);
  nn::ParameterList Parameters();
  nn::ImageShape input_shape() const { return shapes_.front(); }
  nn::ImageShape output_shape() const { return shapes_.back(); }
  int feature_size() const { return shapes_.back().size(); }

 private:
  std::vector<nn::Conv2d> convs_;
  std::vector<nn::ImageShape> shapes_;  // input of conv i is shapes_[i]; shapes_.back() the output
};

}  // namespace cfsnav::policy
