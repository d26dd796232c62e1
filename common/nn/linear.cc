#include "common/nn/linear.h"

#include <cassert>

namespace cfsnav::nn {

Linear::Linear(std::string name, int in_features, int out_features)
    : weight_(name + ".weight", in_features, out_features), bias_(name + ".bias", 1, out_features) {}

void Linear::Forward(const Mat& x, Mat* y) const {
  assert(x.cols() == weight_.value.rows());
  y->noalias() = x * weight_.value;
  y->rowwise() += RowVec(bias_.value);
  FlopCounter::Add(2.0 * x.rows() * weight_.value.size());
}

void Linear::Backward(const Mat& x, const Mat& dy, Mat* dx) {
  weight_.grad.noalias() += x.transpose() * dy;
  bias_.grad += dy.colwise().sum();
  if (dx != nullptr) dx->noalias() = dy * weight_.value.transpose();
  FlopCounter::Add(2.0 * x.rows() * weight_.value.size() * (dx != nullptr ? 2 : 1));
}

}  // namespace cfsnav::nn
