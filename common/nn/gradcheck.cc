#include "common/nn/gradcheck.h"

#include <cmath>
#include <sstream>

namespace cfsnav::nn {

GradCheckResult CheckGradient(Mat* values, const Mat& analytic, const std::function<double()>& loss,
                              double step, int max_entries, std::mt19937_64* rng, double abs_floor) {
  GradCheckResult result;
  const auto n = values->size();
  std::uniform_int_distribution<Eigen::Index> pick(0, n - 1);
  const bool all = n <= max_entries;
  const Eigen::Index count = all ? n : max_entries;
  for (Eigen::Index j = 0; j < count; ++j) {
    const Eigen::Index i = all ? j : pick(*rng);
    float& v = values->data()[i];
    const float original = v;
    v = static_cast<float>(original + step);
    const double plus = loss();
    v = static_cast<float>(original - step);
    const double minus = loss();
    v = original;
    // The step actually taken in float, not the one asked for.
    const double taken = (static_cast<double>(static_cast<float>(original + step)) -
                          static_cast<double>(static_cast<float>(original - step)));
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

}  // namespace cfsnav::nn
