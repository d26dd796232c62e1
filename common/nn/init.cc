#include "common/nn/init.h"

#include <cmath>

#include <Eigen/QR>

namespace cfsnav::nn {

Mat Orthogonal(int rows, int cols, Scalar gain, std::mt19937_64* rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  const int big = std::max(rows, cols), small = std::min(rows, cols);
  Eigen::MatrixXd a(big, small);
  for (Eigen::Index i = 0; i < a.size(); ++i) a.data()[i] = normal(*rng);
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(big, small);
  // Sign fix so that the distribution is uniform (Haar), as torch.nn.init.orthogonal_ does.
  const Eigen::VectorXd d = qr.matrixQR().diagonal();
  for (int j = 0; j < small; ++j) {
    if (d(j) < 0) q.col(j) *= -1.0;
  }
  Mat out = (rows >= cols ? q : Eigen::MatrixXd(q.transpose())).cast<Scalar>();
  return gain * out;
}

void InitOrthogonal(Parameter* weight, Parameter* bias, std::mt19937_64* rng, Scalar gain) {
  weight->value = Orthogonal(static_cast<int>(weight->value.rows()), static_cast<int>(weight->value.cols()), gain, rng);
  if (bias != nullptr) bias->value.setZero();
}

void InitDeltaOrthogonal(Parameter* weight, Parameter* bias, int in_channels, std::mt19937_64* rng) {
  weight->value.setZero();
  weight->value.middleRows(4 * in_channels, in_channels) =
      Orthogonal(in_channels, static_cast<int>(weight->value.cols()), std::sqrt(Scalar(2.0)), rng);
  if (bias != nullptr) bias->value.setZero();
}

}  // namespace cfsnav::nn
