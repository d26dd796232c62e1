#include "common/policy/policy.h"

namespace cfsnav::policy {

nn::ParameterList PolicyParameters(ConvTrunk* trunk, GaussianActor* actor) {
  nn::ParameterList out = trunk->Parameters();
  nn::Append(actor->Parameters(), &out);
  return out;
}

Policy::Policy(const PolicySpec& spec)
    : spec_(spec),
      trunk_("encoder", spec.observation.frames, spec.observation.height, spec.observation.width, spec.num_conv_layers,
             spec.num_filters, spec.precision),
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
  GaussianActorActivations acts;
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

void Policy::ActOnSwarm(std::span<const float> frames, std::span<const float> vector_obs, int uavs, bool deterministic,
                        std::mt19937_64* rng, std::vector<float>* actions) const {
  using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const Eigen::Index n = uavs;
  const nn::Mat obs =
      Eigen::Map<const RowMajor>(frames.data(), n, static_cast<Eigen::Index>(frames.size()) / n).cast<Scalar>();
  const nn::Mat vec = Eigen::Map<const RowMajor>(vector_obs.data(), n, kVectorObsDim).cast<Scalar>();
  nn::Mat act;
  Act(obs, vec, deterministic, rng, &act);
  actions->resize(static_cast<std::size_t>(n) * kActionDim);
  Eigen::Map<RowMajor>(actions->data(), n, kActionDim) = act.cast<float>();
}

Status Policy::LoadFlat(std::span<const float> flat, uint64_t fingerprint, int64_t learner_step) {
  CFSNAV_RETURN_IF_ERROR(nn::LoadFlatValues(Parameters(), flat, fingerprint));
  actor_.SetUpdate(learner_step);
  return Status::Ok();
}

}  // namespace cfsnav::policy
