#include "common/nn/adam.h"

#include <cmath>

namespace cfsnav::nn {

Adam::Adam(ParameterList params, AdamOptions options) : params_(std::move(params)), options_(options) {
  for (const Parameter* p : params_) {
    m_.push_back(Mat::Zero(p->value.rows(), p->value.cols()));
    v_.push_back(Mat::Zero(p->value.rows(), p->value.cols()));
  }
}

void Adam::Step() {
  ++steps_;
  const auto& o = options_;
  const Scalar bc1 = Scalar(1.0) - std::pow(o.beta1, static_cast<Scalar>(steps_));
  const Scalar bc2 = Scalar(1.0) - std::pow(o.beta2, static_cast<Scalar>(steps_));
  const Scalar step_size = o.lr / bc1;
  const Scalar inv_sqrt_bc2 = Scalar(1.0) / std::sqrt(bc2);
  for (std::size_t i = 0; i < params_.size(); ++i) {
    Parameter* p = params_[i];
    auto g = p->grad.array();
    auto m = m_[i].array();
    auto v = v_[i].array();
    if (o.weight_decay != Scalar(0.0) && o.decoupled_weight_decay) p->value *= Scalar(1.0) - o.lr * o.weight_decay;
    if (o.weight_decay != Scalar(0.0) && !o.decoupled_weight_decay) {
      m = o.beta1 * m + (Scalar(1.0) - o.beta1) * (g + o.weight_decay * p->value.array());
      v = o.beta2 * v + (Scalar(1.0) - o.beta2) * (g + o.weight_decay * p->value.array()).square();
    } else {
      m = o.beta1 * m + (Scalar(1.0) - o.beta1) * g;
      v = o.beta2 * v + (Scalar(1.0) - o.beta2) * g.square();
    }
    p->value.array() -= step_size * m / (v.sqrt() * inv_sqrt_bc2 + o.eps);
  }
}

}  // namespace cfsnav::nn
