#include "common/stats/power.h"

#include <cmath>

#include "common/stats/distributions.h"

namespace cfsnav::stats {

double PowerOfTwoSampleTest(double sd, double difference, int seeds, double alpha) {
  if (seeds < 2) return 0;
  if (sd <= 0) return difference != 0 ? 1 : alpha;
  const double dof = 2.0 * seeds - 2;
  const double critical = StudentTQuantile(1 - alpha / 2, dof);
  const double shift = std::abs(difference) / (sd * std::sqrt(2.0 / seeds));
  return (1 - StudentTCdf(critical - shift, dof)) + StudentTCdf(-critical - shift, dof);
}

int SeedsForDifference(double sd, double difference, double alpha, double power, int max_seeds) {
  if (sd <= 0) return 2;
  if (difference == 0) return -1;
  if (PowerOfTwoSampleTest(sd, difference, max_seeds, alpha) < power) return -1;
  // The power grows with the seeds: the fewest that reach it, by bisection over [2, max_seeds].
  int lo = 2, hi = max_seeds;
  while (lo < hi) {
    const int mid = lo + (hi - lo) / 2;
    if (PowerOfTwoSampleTest(sd, difference, mid, alpha) >= power) {
      hi = mid;
    } else {
      lo = mid + 1;
    }
  }
  return lo;
}

}  // namespace cfsnav::stats
