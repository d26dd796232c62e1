#include "common/policy/policy.h"

namespace cfsnav::policy {

nn::ParameterList PolicyParameters(ConvTrunk* trunk, GaussianActor* actor) {
  nn::ParameterList out = trunk->Parameters();
  nn::Append(actor->Parameters(), &out);
  return out;
}

Policy::Policy(const PolicySpec& spec)
    : spec_(spec),
      trunk_("encoder", spec.frames, spec.height, spec.width, spec.num_conv_layers, spec.num_filters),
      actor_(spec, trunk_.feature_size()) {}

void Policy::Init(uint64_t seed) {
  std::mt19937_64 rng(seed);
  trunk_.Init(&rng);
  actor_.Init(&rng);
}

void Policy::Act(const nn::Mat& frames, const nn::Mat& vec, bool deterministic, std::mt19937_64* rng,
                 nn::Mat* actions) const {
  ConvTrunkActivations conv;
  trunk_.Forward(frames, &conv);
  ActorActivations acts;
  if (deterministic) {
    actor_.Forward(conv.features(), vec, nullptr, &acts);
  } else {
    std::normal_distribution<Scalar> normal(Scalar(0.0), Scalar(1.0));
    nn::Mat noise(frames.rows(), kActionDim);
    for (Eigen::Index i = 0; i < noise.size(); ++i) noise.data()[i] = normal(*rng);
    actor_.Forward(conv.features(), vec, &noise, &acts);
  }
  *actions = acts.pi_tanh;
}

Status Policy::LoadFlat(std::span<const float> flat, uint64_t fingerprint) {
  return nn::LoadFlatValues(Parameters(), flat, fingerprint);
}

}  // namespace cfsnav::policy
