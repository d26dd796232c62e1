#include "common/stats/distributions.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

namespace cfsnav::stats {
namespace {

// The continued fraction of I_x(a, b), evaluated by the modified Lentz method; it converges
// fast for x < (a + 1) / (a + b + 2), and RegularizedBeta uses the symmetry beyond that.
double BetaContinuedFraction(double x, double a, double b) {
  constexpr double kTiny = 1e-300, kEpsilon = 1e-15;
  const auto guard = [](double v) { return std::abs(v) < kTiny ? kTiny : v; };
  double c = 1, d = 1 / guard(1 - (a + b) * x / (a + 1)), h = d;
  for (int m = 1; m <= 1000; ++m) {
    const double m2 = 2.0 * m;
    double term = m * (b - m) * x / ((a - 1 + m2) * (a + m2));
    d = 1 / guard(1 + term * d);
    c = guard(1 + term / c);
    h *= d * c;
    term = -(a + m) * (a + b + m) * x / ((a + m2) * (a + 1 + m2));
    d = 1 / guard(1 + term * d);
    c = guard(1 + term / c);
    const double step = d * c;
    h *= step;
    if (std::abs(step - 1) < kEpsilon) break;
  }
  return h;
}

// The x in [lo, hi] where the increasing `f` crosses `target`, by bisection to double precision.
double Bisect(const std::function<double(double)>& f, double target, double lo, double hi) {
  for (int i = 0; i < 200 && lo < hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid == lo || mid == hi) break;
    (f(mid) < target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double BetaQuantile(double p, double a, double b) {
  return Bisect([a, b](double x) { return RegularizedBeta(x, a, b); }, p, 0, 1);
}

}  // namespace

double RegularizedBeta(double x, double a, double b) {
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  const double log_front = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  const double front = std::exp(log_front);
  if (x < (a + 1) / (a + b + 2)) return front * BetaContinuedFraction(x, a, b) / a;
  return 1 - front * BetaContinuedFraction(1 - x, b, a) / b;
}

double NormalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

double NormalQuantile(double p) {
  if (p <= 0) return -std::numeric_limits<double>::infinity();
  if (p >= 1) return std::numeric_limits<double>::infinity();
  return Bisect(NormalCdf, p, -40, 40);
}

double StudentTCdf(double t, double dof) {
  if (std::isinf(t)) return t > 0 ? 1 : 0;
  const double tail = 0.5 * RegularizedBeta(dof / (dof + t * t), dof / 2, 0.5);
  return t > 0 ? 1 - tail : tail;
}

double StudentTQuantile(double p, double dof) {
  if (p <= 0) return -std::numeric_limits<double>::infinity();
  if (p >= 1) return std::numeric_limits<double>::infinity();
  if (p == 0.5) return 0;
  // Symmetric: the upper quantile, found between 0 and a bound doubled until it lies beyond p.
  const double upper = std::max(p, 1 - p);
  double hi = 2;
  while (StudentTCdf(hi, dof) < upper && hi < 1e300) hi *= 2;
  const double t = Bisect([dof](double v) { return StudentTCdf(v, dof); }, upper, 0, hi);
  return p > 0.5 ? t : -t;
}

Interval ClopperPearsonInterval(int successes, int trials, double level) {
  if (trials <= 0) return {0, 1};
  const double tail = (1 - level) / 2;
  const double k = successes, n = trials;
  return {successes == 0 ? 0.0 : BetaQuantile(tail, k, n - k + 1),
          successes == trials ? 1.0 : BetaQuantile(1 - tail, k + 1, n - k)};
}

Interval WilsonInterval(double successes, double trials, double z) {
  if (trials <= 0) return {0, 1};
  const double p = successes / trials, z2 = z * z;
  const double center = (p + z2 / (2 * trials)) / (1 + z2 / trials);
  const double half = z * std::sqrt(p * (1 - p) / trials + z2 / (4 * trials * trials)) / (1 + z2 / trials);
  return {std::max(0.0, center - half), std::min(1.0, center + half)};
}

}  // namespace cfsnav::stats
