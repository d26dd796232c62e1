#include "common/policy/encoder_head.h"

#include "common/nn/activations.h"
#include "common/nn/init.h"

namespace cfsnav::policy {

EncoderHead::EncoderHead(std::string name, int feature_size, int latent_dim, nn::Precision precision)
    : fc_(name + ".fc", feature_size, latent_dim), ln_(name + ".ln", latent_dim) {
  fc_.set_precision(precision);
}

void EncoderHead::Forward(const nn::Mat& features, EncoderHeadActivations* acts) const {
  fc_.Forward(features, &acts->fc);
  ln_.Forward(acts->fc, &acts->latent, &acts->ln);
  nn::TanhInPlace(&acts->latent);
}

void EncoderHead::Backward(const nn::Mat& features, const EncoderHeadActivations& acts, const nn::Mat& d_latent,
                           nn::Mat* d_features) {
  nn::Mat grad = d_latent;
  nn::TanhBackwardInPlace(acts.latent, &grad);
  nn::Mat d_fc;
  ln_.Backward(acts.ln, grad, &d_fc);
  fc_.Backward(features, d_fc, d_features);
}

void EncoderHead::Init(std::mt19937_64* rng) { nn::InitOrthogonal(&fc_.weight(), &fc_.bias(), rng); }

nn::ParameterList EncoderHead::Parameters() {
  nn::ParameterList out = fc_.Parameters();
  nn::Append(ln_.Parameters(), &out);
  return out;
}

}  // namespace cfsnav::policy
