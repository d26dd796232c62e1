// Shared by the layer tests: random tensors and the probe loss L = sum(y .* R) in double, whose
// gradient with respect to y is R.
#pragma once

#include <random>

#include "common/nn/gradcheck.h"
#include "common/nn/tensor.h"

namespace cfsnav::nn::testing {

inline Mat RandomMat(int rows, int cols, std::mt19937_64* rng, float scale = 1.0f) {
  std::normal_distribution<float> normal(0.0f, scale);
  Mat m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = normal(*rng);
  return m;
}

inline double Probe(const Mat& y, const Mat& r) { return (y.cast<double>().array() * r.cast<double>().array()).sum(); }

}  // namespace cfsnav::nn::testing
