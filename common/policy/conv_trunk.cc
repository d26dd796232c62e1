#include "common/policy/conv_trunk.h"

#include <cassert>

#include "common/nn/activations.h"
#include "common/nn/init.h"

namespace cfsnav::policy {

ConvTrunk::ConvTrunk(std::string name, int frames, int height, int width, int num_layers, int num_filters,
                     nn::Precision precision) {
  // The observation stack is NCHW; the first conv's im2col reads it as such and every later
  // layer works channels-last.
  shapes_.push_back({height, width, frames});
  for (int i = 0; i < num_layers; ++i) {
    const bool first = i == 0;
    convs_.emplace_back(name + ".conv" + std::to_string(i), first ? frames : num_filters, num_filters, first ? 2 : 1,
                        first ? nn::Layout::kNCHW : nn::Layout::kNHWC);
    convs_.back().set_precision(precision);
    shapes_.push_back(convs_.back().OutputShape(shapes_.back()));
    assert(shapes_.back().h >= 1 && shapes_.back().w >= 1);
  }
}

void ConvTrunk::Forward(const nn::Mat& frames, ConvTrunkActivations* acts) const {
  acts->outputs.resize(convs_.size());
  const nn::Mat* x = &frames;
  for (std::size_t i = 0; i < convs_.size(); ++i) {
    convs_[i].Forward(*x, shapes_[i], &acts->outputs[i]);
    nn::ReluInPlace(&acts->outputs[i]);
    x = &acts->outputs[i];
  }
}

void ConvTrunk::Backward(const nn::Mat& frames, const ConvTrunkActivations& acts, const nn::Mat& d_features) {
  nn::Mat grad = d_features;
  nn::Mat d_input;
  for (std::size_t i = convs_.size(); i-- > 0;) {
    nn::ReluBackwardInPlace(acts.outputs[i], &grad);
    const nn::Mat& input = i == 0 ? frames : acts.outputs[i - 1];
    convs_[i].Backward(input, shapes_[i], grad, i == 0 ? nullptr : &d_input);
    if (i > 0) grad.swap(d_input);
  }
}

void ConvTrunk::Init(std::mt19937_64* rng) {
  for (std::size_t i = 0; i < convs_.size(); ++i) {
    nn::InitDeltaOrthogonal(&convs_[i].weight(), &convs_[i].bias(), shapes_[i].c, rng);
  }
}

nn::ParameterList ConvTrunk::Parameters() {
  nn::ParameterList out;
  for (auto& c : convs_) {
    nn::Append(c.Parameters(), &out);
  }
  return out;
}

}  // namespace cfsnav::policy
