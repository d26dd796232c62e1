#include "common/policy/cfs_mask.h"

#include <cmath>
#include "common/nn/activations.h"

#include "common/nn/init.h"

namespace cfsnav::policy {

CfsMask::CfsMask(std::string name, int channels, int mlp_hidden, Scalar eps, Scalar init_weight, bool all_open_start)
    : eps_(eps),
      init_weight_(init_weight),
      all_open_start_(all_open_start),
      weight_(name + ".w", 1, channels),
      fc1_(name + ".fc1", channels, mlp_hidden),
      fc2_(name + ".fc2", mlp_hidden, channels) {
  weight_.value.setConstant(init_weight);
}

void CfsMask::ComputeMask(CfsMaskCache* cache) const {
  cache->w = weight_.value;
  fc1_.Forward(cache->w, &cache->hidden);
  nn::ReluInPlace(&cache->hidden);
  fc2_.Forward(cache->hidden, &cache->w_hat);
  nn::ReluInPlace(&cache->w_hat);
  const auto sq = cache->w_hat.array().square();
  cache->mask = sq / (sq + eps_);
}

void CfsMask::Apply(const CfsMaskCache& cache, const nn::Mat& x, nn::Mat* out) const {
  *out = x.array().rowwise() * nn::RowVec(cache.mask).array();
}

void CfsMask::Backward(const CfsMaskCache& cache, const nn::Mat& x, const nn::Mat& d_out, nn::Mat* dx) {
  if (dx != nullptr) *dx = d_out.array().rowwise() * nn::RowVec(cache.mask).array();
  const nn::Mat d_mask = (d_out.array() * x.array()).colwise().sum();
  // dm/dw_hat = 2 w_hat eps / (w_hat^2 + eps)^2; the ReLU passes it where w_hat > 0.
  const auto wh = cache.w_hat.array();
  const auto denom = wh.square() + eps_;
  nn::Mat d_w_hat = d_mask.array() * (Scalar(2.0) * eps_ * wh / denom.square());
  nn::ReluBackwardInPlace(cache.w_hat, &d_w_hat);
  nn::Mat d_hidden, d_w;
  fc2_.Backward(cache.hidden, d_w_hat, &d_hidden);
  nn::ReluBackwardInPlace(cache.hidden, &d_hidden);
  fc1_.Backward(cache.w, d_hidden, &d_w);
  weight_.grad += d_w;
}

Scalar CfsMask::ZeroFraction(const CfsMaskCache& cache) {
  return static_cast<Scalar>((cache.mask.array() == Scalar(0.0)).count()) / static_cast<Scalar>(cache.mask.size());
}

void CfsMask::Init(std::mt19937_64* rng) {
  weight_.value.setConstant(init_weight_);
  nn::InitOrthogonal(&fc1_.weight(), &fc1_.bias(), rng);
  nn::InitOrthogonal(&fc2_.weight(), &fc2_.bias(), rng);
  if (!all_open_start_) return;
  // The mask does not depend on the input: its pre-activation at init is known, and raising
  // the bias by what a channel lacks puts every w_hat at margin or above (m >= 100/101).
  CfsMaskCache cache;
  cache.w = weight_.value;
  fc1_.Forward(cache.w, &cache.hidden);
  nn::ReluInPlace(&cache.hidden);
  nn::Mat pre;
  fc2_.Forward(cache.hidden, &pre);
  const Scalar margin = Scalar(10.0) * std::sqrt(eps_);
  for (Eigen::Index c = 0; c < pre.cols(); ++c) {
    if (pre(0, c) < margin) fc2_.bias().value(0, c) += margin - pre(0, c);
  }
}

nn::ParameterList CfsMask::Parameters() {
  nn::ParameterList out{&weight_};
  nn::Append(fc1_.Parameters(), &out);
  nn::Append(fc2_.Parameters(), &out);
  return out;
}

}  // namespace cfsnav::policy
