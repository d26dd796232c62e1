#include "common/plot/smoothing.h"

#include <cmath>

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

}  // namespace cfsnav::plot
