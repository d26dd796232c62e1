#include "common/nn/gradcheck.h"

#include <cmath>
#include <sstream>

namespace cfsnav::nn {

GradCheckResult CheckGradient(Mat* values, const Mat& analytic, const std::function<double()>& loss, double step,
                              int max_entries, std::mt19937_64* rng, double abs_floor) {
  GradCheckResult result;
  const auto n = values->size();
  std::uniform_int_distribution<Eigen::Index> pick(0, n - 1);
  const bool all = n <= max_entries;
  const Eigen::Index count = all ? n : max_entries;
  for (Eigen::Index j = 0; j < count; ++j) {
    const Eigen::Index i = all ? j : pick(*rng);
    Scalar& v = values->data()[i];
    const Scalar original = v;
    v = static_cast<Scalar>(original + step);
    const double plus = loss();
    v = static_cast<Scalar>(original - step);
    const double minus = loss();
    v = original;
    // The step actually taken in float, not the one asked for.
    const double taken = (static_cast<double>(static_cast<Scalar>(original + step)) -
                          static_cast<double>(static_cast<Scalar>(original - step)));
    const double numeric = (plus - minus) / taken;
    const double a = analytic.data()[i];
    const double rel = std::abs(a - numeric) / std::max({std::abs(a), std::abs(numeric), abs_floor});
    ++result.checked;
    if (rel > result.max_rel_error) {
      result.max_rel_error = rel;
      std::ostringstream w;
      w << "entry " << i << ": analytic " << a << ", numeric " << numeric;
      result.worst = w.str();
    }
  }
  return result;
}

double DirectionalCheck::rel_error() const {
  return std::abs(analytic - numeric) / std::max({std::abs(analytic), std::abs(numeric), 1e-12});
}

DirectionalCheck CheckDirectionalGradient(Mat* values, const Mat& analytic, const std::function<double()>& loss,
                                          double step, std::mt19937_64* rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd v(values->rows(), values->cols());
  for (Eigen::Index i = 0; i < v.size(); ++i) v.data()[i] = normal(*rng);
  v /= v.norm();
  const Mat original = *values;
  const Mat plus = (original.cast<double>() + step * v).cast<Scalar>();
  const Mat minus = (original.cast<double>() - step * v).cast<Scalar>();
  // The direction actually taken after rounding to float.
  const Eigen::MatrixXd taken = (plus.cast<double>() - minus.cast<double>()) / 2.0;
  *values = plus;
  const double l_plus = loss();
  *values = minus;
  const double l_minus = loss();
  *values = original;
  DirectionalCheck r;
  r.numeric = (l_plus - l_minus) / 2.0;
  r.analytic = (analytic.cast<double>().array() * taken.array()).sum();
  return r;
}

}  // namespace cfsnav::nn
