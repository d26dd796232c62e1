#include "common/policy/cfs_mask.h"

#include <algorithm>
#include <cmath>

#include "common/nn/activations.h"
#include "common/nn/init.h"

namespace cfsnav::policy {
namespace {

Scalar Sigmoid(Scalar x) { return Scalar(1.0) / (Scalar(1.0) + std::exp(-x)); }

// log(-gamma / zeta): P(m > 0) = sigmoid(log alpha - beta log(-gamma / zeta)).
Scalar ConcreteShift() { return CfsMask::kConcreteBeta * std::log(-CfsMask::kConcreteGamma / CfsMask::kConcreteZeta); }

// The q-th quantile (0..1) of a row, by nearest rank.
float Quantile(const nn::Mat& row, double q) {
  std::vector<Scalar> v(row.data(), row.data() + row.size());
  if (v.empty()) return 0;
  const auto k = static_cast<std::size_t>(std::lround(q * static_cast<double>(v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return static_cast<float>(v[k]);
}

}  // namespace

Scalar CfsEpsAt(const CfsSpec& spec, int64_t update) {
  if (spec.eps_start <= 0 || spec.eps_anneal_updates <= 0) return spec.eps;
  const double progress = std::clamp(static_cast<double>(update) / spec.eps_anneal_updates, 0.0, 1.0);
  const double log_eps =
      std::log(static_cast<double>(spec.eps_start)) +
      progress * (std::log(static_cast<double>(spec.eps)) - std::log(static_cast<double>(spec.eps_start)));
  return static_cast<Scalar>(std::exp(log_eps));
}

Scalar CfsL0WeightAt(const CfsSpec& spec, int64_t update) {
  if (spec.l0_anneal_updates <= 0) return spec.l0_weight;
  const double progress = std::clamp(static_cast<double>(update) / spec.l0_anneal_updates, 0.0, 1.0);
  return static_cast<Scalar>(progress * spec.l0_weight);
}

CfsMask::CfsMask(std::string name, int channels, const CfsSpec& spec)
    : spec_(spec),
      eps_(CfsEpsAt(spec, 0)),
      l0_weight_(CfsL0WeightAt(spec, 0)),
      weight_(name + ".w", 1, channels),
      fc1_(name + ".fc1", channels, spec.mlp_hidden),
      fc2_(name + ".fc2", spec.mlp_hidden, channels) {
  weight_.value.setConstant(spec.init_weight);
}

void CfsMask::ComputeMask(CfsMaskCache* cache, std::mt19937_64* gate_rng) const {
  cache->w = weight_.value;
  fc1_.Forward(cache->w, &cache->hidden);
  nn::ReluInPlace(&cache->hidden);
  fc2_.Forward(cache->hidden, &cache->h);
  const Eigen::Index c = cache->h.cols();
  cache->mask.resize(1, c);
  cache->slope.resize(1, c);
  if (spec_.gate != CfsGate::kHardConcrete) {
    cache->gate = cache->h.cwiseMax(Scalar(0.0));  // w_hat
    const auto sq = cache->gate.array().square();
    cache->mask = sq / (sq + eps_);
    if (spec_.gate == CfsGate::kStraightThrough) {
      cache->slope.setOnes();
    } else {  // dm/dh = 2 w_hat eps / (w_hat^2 + eps)^2 where h > 0; the ReLU stops it elsewhere
      cache->slope = Scalar(2.0) * eps_ * cache->gate.array() / (sq + eps_).square();
    }
    return;
  }
  cache->gate = cache->h;  // log alpha
  std::uniform_real_distribution<double> uniform(1e-6, 1.0 - 1e-6);
  const Scalar stretch = kConcreteZeta - kConcreteGamma;
  for (Eigen::Index k = 0; k < c; ++k) {
    Scalar s, ds_dh;
    if (gate_rng != nullptr) {
      const double u = uniform(*gate_rng);
      s = Sigmoid((static_cast<Scalar>(std::log(u) - std::log1p(-u)) + cache->h(0, k)) / kConcreteBeta);
      ds_dh = s * (Scalar(1.0) - s) / kConcreteBeta;
    } else {
      s = Sigmoid(cache->h(0, k));
      ds_dh = s * (Scalar(1.0) - s);
    }
    const Scalar stretched = s * stretch + kConcreteGamma;
    cache->mask(0, k) = std::clamp(stretched, Scalar(0.0), Scalar(1.0));
    cache->slope(0, k) = stretched > Scalar(0.0) && stretched < Scalar(1.0) ? stretch * ds_dh : Scalar(0.0);
  }
}

void CfsMask::Apply(const CfsMaskCache& cache, const nn::Mat& x, nn::Mat* out) const {
  *out = x.array().rowwise() * nn::RowVec(cache.mask).array();
}

Scalar CfsMask::SparsityPenalty(const CfsMaskCache& cache) const {
  if (spec_.gate != CfsGate::kHardConcrete || l0_weight_ <= 0) return Scalar(0.0);
  Scalar open = 0;
  for (Eigen::Index k = 0; k < cache.h.cols(); ++k) open += Sigmoid(cache.h(0, k) - ConcreteShift());
  return l0_weight_ * open / static_cast<Scalar>(cache.h.cols());
}

void CfsMask::Backward(const CfsMaskCache& cache, const nn::Mat& x, const nn::Mat& d_out, nn::Mat* dx) {
  if (dx != nullptr) *dx = d_out.array().rowwise() * nn::RowVec(cache.mask).array();
  const nn::Mat d_mask = (d_out.array() * x.array()).colwise().sum();
  last_data_gradient_ = d_mask.array() * cache.slope.array();
  nn::Mat d_h = last_data_gradient_;
  if (spec_.gate == CfsGate::kHardConcrete && l0_weight_ > 0) {
    const Scalar per_channel = l0_weight_ / static_cast<Scalar>(cache.h.cols());
    for (Eigen::Index k = 0; k < cache.h.cols(); ++k) {
      const Scalar p = Sigmoid(cache.h(0, k) - ConcreteShift());
      d_h(0, k) += per_channel * p * (Scalar(1.0) - p);
    }
  }
  nn::Mat d_hidden, d_w;
  fc2_.Backward(cache.hidden, d_h, &d_hidden);
  nn::ReluBackwardInPlace(cache.hidden, &d_hidden);
  fc1_.Backward(cache.w, d_hidden, &d_w);
  weight_.grad += d_w;
}

Scalar CfsMask::ZeroFraction(const CfsMaskCache& cache) {
  return static_cast<Scalar>((cache.mask.array() == Scalar(0.0)).count()) / static_cast<Scalar>(cache.mask.size());
}

CfsMaskStats CfsMask::Stats(const char* name, const CfsMaskCache& cache) const {
  CfsMaskStats s;
  s.name = name;
  s.zero_fraction = static_cast<float>(ZeroFraction(cache));
  s.gate_p10 = Quantile(cache.gate, 0.1);
  s.gate_p50 = Quantile(cache.gate, 0.5);
  s.gate_p90 = Quantile(cache.gate, 0.9);
  const Eigen::Index c = cache.mask.cols();
  s.mask.resize(static_cast<std::size_t>(c));
  for (Eigen::Index k = 0; k < c; ++k) s.mask[static_cast<std::size_t>(k)] = static_cast<float>(cache.mask(0, k));
  if (last_data_gradient_.cols() == c) {
    s.grad_fraction =
        static_cast<float>((last_data_gradient_.array().abs() > Scalar(1e-6)).count()) / static_cast<float>(c);
  }
  if (static_cast<Eigen::Index>(open_at_init_.size()) == c) {
    for (Eigen::Index k = 0; k < c; ++k) {
      const bool open = cache.mask(0, k) > Scalar(0.0);
      s.opened += open && !open_at_init_[static_cast<std::size_t>(k)];
      s.closed += !open && open_at_init_[static_cast<std::size_t>(k)];
    }
  }
  return s;
}

void CfsMask::Init(std::mt19937_64* rng) {
  weight_.value.setConstant(spec_.init_weight);
  nn::InitOrthogonal(&fc1_.weight(), &fc1_.bias(), rng);
  nn::InitOrthogonal(&fc2_.weight(), &fc2_.bias(), rng);
  if (spec_.all_open_start) {
    // The mask does not depend on the input: its pre-activation at init is known, and raising
    // the bias by what a channel lacks puts every channel at the margin or above: for the
    // paper's mask m >= 100/101 with a steep gradient; for the hard concrete m = 1
    // (sigmoid(3) * 1.2 - 0.1 > 1) one step from the clamp's edge.
    CfsMaskCache cache;
    ComputeMask(&cache);
    const Scalar margin = spec_.gate == CfsGate::kHardConcrete ? Scalar(3.0) : Scalar(10.0) * std::sqrt(eps_);
    for (Eigen::Index c = 0; c < cache.h.cols(); ++c) {
      if (cache.h(0, c) < margin) fc2_.bias().value(0, c) += margin - cache.h(0, c);
    }
  }
  CfsMaskCache cache;
  ComputeMask(&cache);
  open_at_init_.assign(static_cast<std::size_t>(cache.mask.cols()), 0);
  for (Eigen::Index c = 0; c < cache.mask.cols(); ++c)
    open_at_init_[static_cast<std::size_t>(c)] = cache.mask(0, c) > 0;
  last_data_gradient_.resize(0, 0);
}

nn::ParameterList CfsMask::Parameters() {
  nn::ParameterList out{&weight_};
  nn::Append(fc1_.Parameters(), &out);
  nn::Append(fc2_.Parameters(), &out);
  return out;
}

}  // namespace cfsnav::policy
