#include "common/policy/gaussian_actor.h"

#include <cmath>
#include <numbers>

#include "common/nn/activations.h"
#include "common/nn/init.h"

namespace cfsnav::policy {
namespace {

std::optional<CfsMask> MaybeMask(const PolicySpec& spec, bool here, const char* name, int channels) {
  if (!spec.cfs.enabled || !here) return std::nullopt;
  return CfsMask(name, channels, spec.cfs);
}

// out = x masked when the module exists, else x.
void ForwardMask(const std::optional<CfsMask>& mask, const nn::Mat& x, CfsMaskCache* cache, nn::Mat* out,
                 std::mt19937_64* gate_rng) {
  if (!mask) {
    *out = x;
    return;
  }
  mask->ComputeMask(cache, gate_rng);
  mask->Apply(*cache, x, out);
}

// dL/d(masked x) -> dL/dx, accumulating the mask's gradients.
nn::Mat BackwardMask(std::optional<CfsMask>& mask, const CfsMaskCache& cache, const nn::Mat& x, const nn::Mat& d_out) {
  if (!mask) return d_out;
  nn::Mat dx;
  mask->Backward(cache, x, d_out, &dx);
  return dx;
}

}  // namespace

GaussianActor::GaussianActor(const PolicySpec& spec, int feature_size)
    : spec_(spec),
      head_("actor.head", feature_size, spec.latent_dim, spec.precision),
      latent_mask_(MaybeMask(spec, spec.cfs.on_visual_latent, "actor.cfs_latent", spec.latent_dim)),
      input_mask_(MaybeMask(spec, spec.cfs.on_actor_input, "actor.cfs_input", spec.latent_dim + kVectorObsDim)),
      hidden1_mask_(MaybeMask(spec, spec.cfs.on_hidden1, "actor.cfs_hidden1", spec.hidden_dim)),
      hidden2_mask_(MaybeMask(spec, spec.cfs.on_hidden2, "actor.cfs_hidden2", spec.hidden_dim)),
      fc1_("actor.fc1", spec.latent_dim + kVectorObsDim, spec.hidden_dim),
      fc2_("actor.fc2", spec.hidden_dim, spec.hidden_dim),
      fc3_("actor.fc3", spec.hidden_dim, 2 * kActionDim) {
  // The head and the MLP compute in spec.precision; the CFS masks stay float32.
  for (nn::Linear* fc : {&fc1_, &fc2_, &fc3_}) fc->set_precision(spec.precision);
}

void GaussianActor::Forward(const nn::Mat& features, const nn::Mat& vec, const nn::Mat* noise,
                            GaussianActorActivations* a, std::mt19937_64* gate_rng) const {
  head_.Forward(features, &a->head);
  ForwardMask(latent_mask_, a->head.latent, &a->latent_mask, &a->latent_out, gate_rng);
  a->input.resize(features.rows(), spec_.latent_dim + kVectorObsDim);
  a->input << a->latent_out, vec;
  ForwardMask(input_mask_, a->input, &a->input_mask, &a->input_out, gate_rng);
  fc1_.Forward(a->input_out, &a->hidden1);
  nn::ReluInPlace(&a->hidden1);
  ForwardMask(hidden1_mask_, a->hidden1, &a->hidden1_mask, &a->hidden1_out, gate_rng);
  fc2_.Forward(a->hidden1_out, &a->hidden2);
  nn::ReluInPlace(&a->hidden2);
  ForwardMask(hidden2_mask_, a->hidden2, &a->hidden2_mask, &a->hidden2_out, gate_rng);
  fc3_.Forward(a->hidden2_out, &a->head_out);

  const auto mean = a->head_out.leftCols(kActionDim);
  const Scalar half_range = Scalar(0.5) * (spec_.log_std_max - spec_.log_std_min);
  a->log_std = (a->head_out.rightCols(kActionDim).array().tanh() + Scalar(1.0)) * half_range + spec_.log_std_min;
  a->mean_tanh = mean.array().tanh();
  if (noise == nullptr) {
    a->noise.resize(0, 0);
    a->pi = mean;
    a->pi_tanh = a->mean_tanh;
    a->log_pi.resize(0, 0);
    return;
  }
  a->noise = *noise;
  a->pi = mean.array() + noise->array() * a->log_std.array().exp();
  a->pi_tanh = a->pi.array().tanh();
  const Scalar log_norm = Scalar(0.5) * std::log(Scalar(2.0) * std::numbers::pi_v<Scalar>) * kActionDim;
  const auto squash = ((Scalar(1.0) - a->pi_tanh.array().square()).cwiseMax(Scalar(0.0)) + Scalar(1e-6)).log();
  a->log_pi = (-Scalar(0.5) * noise->array().square() - a->log_std.array() - squash).rowwise().sum() - log_norm;
}

void GaussianActor::Backward(const nn::Mat& features, const nn::Mat& vec, const GaussianActorActivations& a,
                             const nn::Mat& d_pi_tanh, const nn::Mat& d_log_pi) {
  (void)vec;  // the vector observation is data: no gradient leaves through it
  const auto t = a.pi_tanh.array();
  const auto one_minus = Scalar(1.0) - t.square();
  const auto d_logpi = d_log_pi.replicate(1, kActionDim).array();
  // pi reaches the loss through tanh(pi) and through the log-prob's tanh correction.
  const nn::Mat d_pi = d_pi_tanh.array() * one_minus +
                       d_logpi * (Scalar(2.0) * t * one_minus / (one_minus.cwiseMax(Scalar(0.0)) + Scalar(1e-6)));
  const Scalar half_range = Scalar(0.5) * (spec_.log_std_max - spec_.log_std_min);
  const auto tanh_raw = (a.log_std.array() - spec_.log_std_min) / half_range - Scalar(1.0);
  const auto d_log_std = d_pi.array() * a.noise.array() * a.log_std.array().exp() - d_logpi;
  nn::Mat d_head_out(d_pi.rows(), 2 * kActionDim);
  d_head_out.leftCols(kActionDim) = d_pi;
  d_head_out.rightCols(kActionDim) = d_log_std * half_range * (Scalar(1.0) - tanh_raw.square());

  nn::Mat grad;
  fc3_.Backward(a.hidden2_out, d_head_out, &grad);
  grad = BackwardMask(hidden2_mask_, a.hidden2_mask, a.hidden2, grad);
  nn::ReluBackwardInPlace(a.hidden2, &grad);
  nn::Mat d_hidden1;
  fc2_.Backward(a.hidden1_out, grad, &d_hidden1);
  d_hidden1 = BackwardMask(hidden1_mask_, a.hidden1_mask, a.hidden1, d_hidden1);
  nn::ReluBackwardInPlace(a.hidden1, &d_hidden1);
  nn::Mat d_input;
  fc1_.Backward(a.input_out, d_hidden1, &d_input);
  d_input = BackwardMask(input_mask_, a.input_mask, a.input, d_input);
  const nn::Mat d_latent = BackwardMask(latent_mask_, a.latent_mask, a.head.latent, d_input.leftCols(spec_.latent_dim));
  head_.Backward(features, a.head, d_latent, nullptr);
}

Scalar GaussianActor::SparsityPenalty(const GaussianActorActivations& a) const {
  Scalar total = 0;
  const auto add = [&](const std::optional<CfsMask>& m, const CfsMaskCache& c) {
    if (m) total += m->SparsityPenalty(c);
  };
  add(latent_mask_, a.latent_mask);
  add(input_mask_, a.input_mask);
  add(hidden1_mask_, a.hidden1_mask);
  add(hidden2_mask_, a.hidden2_mask);
  return total;
}

void GaussianActor::SetUpdate(int64_t update) {
  for (auto* m : {&latent_mask_, &input_mask_, &hidden1_mask_, &hidden2_mask_}) {
    if (*m) (*m)->SetUpdate(update);
  }
}

std::vector<CfsMaskStats> GaussianActor::MaskStats(const GaussianActorActivations& a) const {
  std::vector<CfsMaskStats> out;
  const auto add = [&](const std::optional<CfsMask>& m, const CfsMaskCache& c, const char* name) {
    if (m) out.push_back(m->Stats(name, c));
  };
  add(latent_mask_, a.latent_mask, "latent");
  add(input_mask_, a.input_mask, "input");
  add(hidden1_mask_, a.hidden1_mask, "hidden1");
  add(hidden2_mask_, a.hidden2_mask, "hidden2");
  return out;
}

CfsMasks GaussianActor::DeterministicMasks() const {
  const auto mask_of = [](const std::optional<CfsMask>& m) {
    std::vector<float> out;
    if (!m) return out;
    CfsMaskCache cache;
    m->ComputeMask(&cache, nullptr);
    for (Eigen::Index i = 0; i < cache.mask.size(); ++i) out.push_back(static_cast<float>(cache.mask.data()[i]));
    return out;
  };
  return {mask_of(latent_mask_), mask_of(input_mask_), mask_of(hidden1_mask_), mask_of(hidden2_mask_)};
}

void GaussianActor::Init(std::mt19937_64* rng) {
  head_.Init(rng);
  for (auto* m : {&latent_mask_, &input_mask_, &hidden1_mask_, &hidden2_mask_}) {
    if (*m) (*m)->Init(rng);
  }
  for (auto* fc : {&fc1_, &fc2_, &fc3_}) nn::InitOrthogonal(&fc->weight(), &fc->bias(), rng);
}

nn::ParameterList GaussianActor::Parameters() {
  nn::ParameterList out = head_.Parameters();
  for (auto* m : {&latent_mask_, &input_mask_, &hidden1_mask_, &hidden2_mask_}) {
    if (!*m) continue;
    nn::Append((*m)->Parameters(), &out);
  }
  for (auto* fc : {&fc1_, &fc2_, &fc3_}) {
    nn::Append(fc->Parameters(), &out);
  }
  return out;
}

}  // namespace cfsnav::policy
