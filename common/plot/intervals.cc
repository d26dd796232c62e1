#include "common/plot/intervals.h"

#include <cmath>
#include <limits>

namespace cfsnav::plot {

std::vector<double> SmoothEma(const std::vector<double>& values, double weight) {
  std::vector<double> out(values.size(), std::nan(""));
  double last = 0;
  int seen = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) continue;
    last = last * weight + (1 - weight) * values[i];
    ++seen;
    const double debias = 1 - std::pow(weight, seen);
    out[i] = debias > 0 ? last / debias : values[i];
  }
  return out;
}

Interval WilsonInterval(double successes, double trials, double z) {
  if (trials <= 0) return {0, 1};
  const double p = successes / trials, z2 = z * z;
  const double center = (p + z2 / (2 * trials)) / (1 + z2 / trials);
  const double half = z * std::sqrt(p * (1 - p) / trials + z2 / (4 * trials * trials)) / (1 + z2 / trials);
  return {std::max(0.0, center - half), std::min(1.0, center + half)};
}

double StudentT95(int dof) {
  static constexpr double kTable[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                                      2.201,  2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
                                      2.080,  2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  if (dof < 1) return std::numeric_limits<double>::infinity();
  if (dof <= 30) return kTable[dof - 1];
  // Beyond the table: the normal quantile with the first Cornish-Fisher correction (< 0.1 %).
  const double z = 1.959963984540054;
  return z + (z * z * z + z) / (4.0 * dof);
}

MeanInterval MeanWithInterval(const std::vector<double>& samples) {
  double sum = 0;
  int n = 0;
  for (double v : samples) {
    if (std::isfinite(v)) sum += v, ++n;
  }
  if (n == 0) return {std::nan(""), std::nan(""), std::nan(""), 0};
  const double mean = sum / n;
  if (n == 1) return {mean, mean, mean, 1};
  double squares = 0;
  for (double v : samples) {
    if (std::isfinite(v)) squares += (v - mean) * (v - mean);
  }
  const double half = StudentT95(n - 1) * std::sqrt(squares / (n - 1)) / std::sqrt(static_cast<double>(n));
  return {mean, mean - half, mean + half, n};
}

}  // namespace cfsnav::plot
