#include "common/stats/multiple_comparisons.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace cfsnav::stats {

std::string_view NameOf(Adjustment adjustment) {
  switch (adjustment) {
    case Adjustment::kNone:
      return "none";
    case Adjustment::kHolm:
      return "Holm";
    case Adjustment::kBenjaminiHochberg:
      return "Benjamini-Hochberg";
  }
  return "?";
}

std::vector<double> AdjustPValues(const std::vector<double>& p, Adjustment adjustment) {
  std::vector<double> out = p;
  if (adjustment == Adjustment::kNone) return out;
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (std::isfinite(p[i])) order.push_back(i);
  }
  std::sort(order.begin(), order.end(), [&p](std::size_t x, std::size_t y) { return p[x] < p[y]; });
  const double m = static_cast<double>(order.size());
  if (adjustment == Adjustment::kHolm) {
    double running = 0;  // step-down: never below an earlier (smaller) one's
    for (std::size_t rank = 0; rank < order.size(); ++rank) {
      running = std::max(running, std::min(1.0, (m - static_cast<double>(rank)) * p[order[rank]]));
      out[order[rank]] = running;
    }
    return out;
  }
  double running = 1;  // step-up: never above a later (larger) one's
  for (std::size_t rank = order.size(); rank-- > 0;) {
    running = std::min(running, std::min(1.0, m / static_cast<double>(rank + 1) * p[order[rank]]));
    out[order[rank]] = running;
  }
  return out;
}

}  // namespace cfsnav::stats
