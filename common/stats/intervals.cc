#include "common/stats/intervals.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/stats/distributions.h"
#include "common/stats/moments.h"

namespace cfsnav::stats {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double Logistic(double x) { return 1 / (1 + std::exp(-x)); }

}  // namespace

std::string_view NameOf(IntervalMethod method) {
  switch (method) {
    case IntervalMethod::kStudentT:
      return "t";
    case IntervalMethod::kLogitT:
      return "logit-t";
    case IntervalMethod::kWelchT:
      return "welch-t";
    case IntervalMethod::kPairedT:
      return "paired-t";
  }
  return "?";
}

MeanInterval MeanWithInterval(const std::vector<double>& samples) {
  const std::vector<double> v = Finite(samples);
  const int n = static_cast<int>(v.size());
  if (n == 0) return {kNaN, kNaN, kNaN, 0, IntervalMethod::kStudentT};
  const double mean = Mean(v);
  if (n == 1) return {mean, mean, mean, 1, IntervalMethod::kStudentT};
  const double half = StudentTQuantile(0.975, n - 1) * std::sqrt(Variance(v) / n);
  return {mean, mean - half, mean + half, n, IntervalMethod::kStudentT};
}

MeanInterval RateWithInterval(const std::vector<RateSample>& seeds) {
  std::vector<double> rates, log_odds;
  for (const RateSample& s : seeds) {
    if (s.trials <= 0 || !(s.rate >= 0 && s.rate <= 1)) continue;
    rates.push_back(s.rate);
    const double corrected = (s.rate * s.trials + 0.5) / (s.trials + 1.0);
    log_odds.push_back(std::log(corrected / (1 - corrected)));
  }
  MeanInterval out = MeanWithInterval(rates);
  out.method = IntervalMethod::kLogitT;
  if (out.n < 2) return out;
  const MeanInterval on_odds = MeanWithInterval(log_odds);
  // Seeds all at 0 % (or 100 %) have equal corrected log-odds a little inside (0, 1): the
  // interval is widened to hold the plain mean there.
  out.low = std::min(out.mean, Logistic(on_odds.low));
  out.high = std::max(out.mean, Logistic(on_odds.high));
  return out;
}

MeanInterval DifferenceOfMeans(const std::vector<double>& a_samples, const std::vector<double>& b_samples) {
  const std::vector<double> a = Finite(a_samples), b = Finite(b_samples);
  const int na = static_cast<int>(a.size()), nb = static_cast<int>(b.size());
  const int n = std::min(na, nb);
  if (n == 0) return {kNaN, kNaN, kNaN, 0, IntervalMethod::kWelchT};
  const double difference = Mean(a) - Mean(b);
  if (n == 1) return {difference, difference, difference, 1, IntervalMethod::kWelchT};
  const double va = Variance(a) / na, vb = Variance(b) / nb;
  const double se = std::sqrt(va + vb);
  if (se == 0) return {difference, difference, difference, n, IntervalMethod::kWelchT};
  const double dof = (va + vb) * (va + vb) / (va * va / (na - 1) + vb * vb / (nb - 1));
  const double half = StudentTQuantile(0.975, dof) * se;
  return {difference, difference - half, difference + half, n, IntervalMethod::kWelchT};
}

MeanInterval MeanOfPairedDifferences(const std::vector<double>& differences) {
  MeanInterval out = MeanWithInterval(differences);
  out.method = IntervalMethod::kPairedT;
  return out;
}

MeanInterval Scaled(MeanInterval m, double factor) {
  m.mean *= factor;
  m.low *= factor;
  m.high *= factor;
  return m;
}

}  // namespace cfsnav::stats
