// Element-wise activations, forward in place and backward from the forward's output.
// Pure functions; thread-safe.
#pragma once

#include "common/nn/tensor.h"

namespace cfsnav::nn {

inline void ReluInPlace(Mat* x) { *x = x->cwiseMax(Scalar(0.0)); }
// dy *= (y > 0), with y the ReLU's output.
inline void ReluBackwardInPlace(const Mat& y, Mat* dy) {
  *dy = (y.array() > Scalar(0.0)).select(dy->array(), Scalar(0.0));
}

inline void TanhInPlace(Mat* x) { *x = x->array().tanh(); }
// dy *= 1 - y^2, with y the tanh's output.
inline void TanhBackwardInPlace(const Mat& y, Mat* dy) { *dy = dy->array() * (Scalar(1.0) - y.array().square()); }

}  // namespace cfsnav::nn
