#include "common/nn/linear.h"

#include <cassert>

#include "common/nn/layer_profile.h"

namespace cfsnav::nn {
namespace {

// Below this many rows a product's time is reading its weights, and rounding them to bf16 on
// every call costs more than bf16 saves: the actors' inference (8 rows) ran actor.fc2 in 0.78
// ms in bf16 against 0.44 in float32 (cfsnav-bench-learner --profile). Such calls stay float32.
constexpr Eigen::Index kBf16MinRows = 32;

}  // namespace

bool Linear::UseBf16(Eigen::Index rows) const { return precision_ == Precision::kBf16 && rows >= kBf16MinRows; }

Linear::Linear(std::string name, int in_features, int out_features)
    : weight_(name + ".weight", in_features, out_features), bias_(name + ".bias", 1, out_features) {}

void Linear::Forward(const Mat& x, Mat* y) const {
  const LayerProfile::Scope timed(weight_.name, LayerProfile::kForward);
  assert(x.cols() == weight_.value.rows());
#ifndef CFSNAV_NN_DOUBLE
  if (UseBf16(x.rows())) {
    y->resize(x.rows(), weight_.value.cols());
    bf16::MatMul(x.data(), false, weight_.value.data(), false, static_cast<int>(x.rows()), out_features(),
                 in_features(), y->data(), false);
    y->rowwise() += RowVec(bias_.value);
    return;
  }
#endif
  y->noalias() = x * weight_.value;
  y->rowwise() += RowVec(bias_.value);
  FlopCounter::Add(2.0 * x.rows() * weight_.value.size());
}

void Linear::Backward(const Mat& x, const Mat& dy, Mat* dx) {
  const LayerProfile::Scope timed(weight_.name, LayerProfile::kBackward);
  bias_.grad += dy.colwise().sum();
#ifndef CFSNAV_NN_DOUBLE
  if (UseBf16(x.rows())) {
    const int n = static_cast<int>(x.rows());
    bf16::MatMul(x.data(), true, dy.data(), false, in_features(), out_features(), n, weight_.grad.data(), true);
    if (dx != nullptr) {
      dx->resize(n, in_features());
      bf16::MatMul(dy.data(), false, weight_.value.data(), true, n, in_features(), out_features(), dx->data(), false);
    }
    return;
  }
#endif
  weight_.grad.noalias() += x.transpose() * dy;
  if (dx != nullptr) dx->noalias() = dy * weight_.value.transpose();
  FlopCounter::Add(2.0 * x.rows() * weight_.value.size() * (dx != nullptr ? 2 : 1));
}

}  // namespace cfsnav::nn
