#include "common/stats/moments.h"

#include <cmath>
#include <limits>

namespace cfsnav::stats {

std::vector<double> Finite(const std::vector<double>& samples) {
  std::vector<double> out;
  for (double v : samples) {
    if (std::isfinite(v)) out.push_back(v);
  }
  return out;
}

double Mean(const std::vector<double>& samples) {
  const std::vector<double> v = Finite(samples);
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

double Variance(const std::vector<double>& samples) {
  const std::vector<double> v = Finite(samples);
  if (v.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  const double mean = Mean(v);
  double squares = 0;
  for (double x : v) squares += (x - mean) * (x - mean);
  return squares / static_cast<double>(v.size() - 1);
}

double Correlation(const std::vector<double>& a_samples, const std::vector<double>& b_samples) {
  std::vector<double> a, b;
  for (std::size_t i = 0; i < a_samples.size() && i < b_samples.size(); ++i) {
    if (std::isfinite(a_samples[i]) && std::isfinite(b_samples[i]))
      a.push_back(a_samples[i]), b.push_back(b_samples[i]);
  }
  if (a.size() < 3) return std::numeric_limits<double>::quiet_NaN();
  const double ma = Mean(a), mb = Mean(b);
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace cfsnav::stats
