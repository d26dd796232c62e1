#include "common/nn/layer_norm.h"

namespace cfsnav::nn {

LayerNorm::LayerNorm(std::string name, int features, Scalar eps)
    : eps_(eps), gain_(name + ".gain", 1, features), bias_(name + ".bias", 1, features) {
  gain_.value.setOnes();
}

void LayerNorm::Forward(const Mat& x, Mat* y, LayerNormCache* cache) const {
  const auto d = static_cast<Scalar>(x.cols());
  const ColVec mean = x.rowwise().sum() / d;
  cache->normalized = x.colwise() - mean;
  const ColVec var = cache->normalized.array().square().rowwise().sum() / d;
  cache->inv_std = (var.array() + eps_).rsqrt();
  cache->normalized = cache->inv_std.asDiagonal() * cache->normalized;
  *y = (cache->normalized.array().rowwise() * RowVec(gain_.value).array()).rowwise() + RowVec(bias_.value).array();
}

void LayerNorm::Backward(const LayerNormCache& cache, const Mat& dy, Mat* dx) {
  const Mat& xhat = cache.normalized;
  gain_.grad += (dy.array() * xhat.array()).colwise().sum().matrix();
  bias_.grad += dy.colwise().sum();
  if (dx == nullptr) return;
  const auto d = static_cast<Scalar>(dy.cols());
  const Mat dxhat = dy.array().rowwise() * RowVec(gain_.value).array();
  const ColVec mean_dxhat = dxhat.rowwise().sum() / d;
  const ColVec mean_dxhat_xhat = (dxhat.array() * xhat.array()).rowwise().sum() / d;
  Mat centred = dxhat.colwise() - mean_dxhat;
  centred -= mean_dxhat_xhat.asDiagonal() * xhat;
  *dx = cache.inv_std.asDiagonal() * centred;
}

}  // namespace cfsnav::nn
