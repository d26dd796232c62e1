#include "learner/sac/decoder.h"

#include <cassert>

#include "common/nn/activations.h"
#include "common/nn/init.h"

namespace cfsnav::learner::sac {

Decoder::Decoder(const policy::PolicySpec& spec, nn::ImageShape feature_shape)
    : fc_("decoder.fc", spec.latent_dim, feature_shape.size()) {
  shapes_.push_back(feature_shape);
  for (int i = 0; i + 1 < spec.num_conv_layers; ++i) {
    deconvs_.emplace_back("decoder.deconv" + std::to_string(i), spec.num_filters, spec.num_filters, 1);
    shapes_.push_back(deconvs_.back().OutputShape(shapes_.back()));
  }
  // The encoder's first conv maps H to (H - 3) / 2 + 1; output padding restores H exactly.
  const int before = shapes_.back().h;
  const int output_padding = spec.observation.height - ((before - 1) * 2 + 3);
  assert(output_padding == spec.observation.width - ((shapes_.back().w - 1) * 2 + 3));
  deconvs_.emplace_back("decoder.deconv" + std::to_string(deconvs_.size()), spec.num_filters, spec.observation.frames,
                        2, output_padding);
  shapes_.push_back(deconvs_.back().OutputShape(shapes_.back()));
  assert(shapes_.back().h == spec.observation.height && shapes_.back().w == spec.observation.width);
  fc_.set_precision(spec.precision);
  for (auto& deconv : deconvs_) deconv.set_precision(spec.precision);
}

void Decoder::Forward(const nn::Mat& latent, DecoderActivations* a) const {
  fc_.Forward(latent, &a->fc);
  nn::ReluInPlace(&a->fc);
  a->deconvs.resize(deconvs_.size());
  const nn::Mat* x = &a->fc;
  for (std::size_t i = 0; i < deconvs_.size(); ++i) {
    deconvs_[i].Forward(*x, shapes_[i], &a->deconvs[i]);
    if (i + 1 < deconvs_.size()) nn::ReluInPlace(&a->deconvs[i]);
    x = &a->deconvs[i];
  }
}

void Decoder::Backward(const nn::Mat& latent, const DecoderActivations& a, const nn::Mat& d_reconstruction,
                       nn::Mat* d_latent) {
  nn::Mat grad = d_reconstruction, d_input;
  for (std::size_t i = deconvs_.size(); i-- > 0;) {
    if (i + 1 < deconvs_.size()) nn::ReluBackwardInPlace(a.deconvs[i], &grad);
    const nn::Mat& input = i == 0 ? a.fc : a.deconvs[i - 1];
    deconvs_[i].Backward(input, shapes_[i], grad, &d_input);
    grad.swap(d_input);
  }
  nn::ReluBackwardInPlace(a.fc, &grad);
  fc_.Backward(latent, grad, d_latent);
}

void Decoder::Init(std::mt19937_64* rng) {
  nn::InitOrthogonal(&fc_.weight(), &fc_.bias(), rng);
  for (std::size_t i = 0; i < deconvs_.size(); ++i) {
    nn::InitDeltaOrthogonal(&deconvs_[i].weight(), &deconvs_[i].bias(), shapes_[i].c, rng);
  }
}

nn::ParameterList Decoder::Parameters() {
  nn::ParameterList out = fc_.Parameters();
  for (auto& d : deconvs_) {
    nn::Append(d.Parameters(), &out);
  }
  return out;
}

}  // namespace cfsnav::learner::sac
