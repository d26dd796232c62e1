#include "common/stats/permutation_test.h"

#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "common/stats/moments.h"

namespace cfsnav::stats {
namespace {

// Whether a relabeling's statistic is at least as extreme as the observed one (a relative
// tolerance, so that the observed labeling and its mirror count despite rounding).
bool AtLeastAsExtreme(double statistic, double observed) {
  return std::abs(statistic) >= std::abs(observed) * (1 - 1e-12) - 1e-12;
}

// C(n, k) as a double (exact for the sizes that are enumerated).
double Choose(int n, int k) {
  double c = 1;
  for (int i = 1; i <= k; ++i) c = c * (n - k + i) / i;
  return c;
}

// Every way of choosing `left` more of values[from..] into the first sample: counts those whose
// mean difference is at least as extreme as `observed`.
void CountSubsets(const std::vector<double>& values, std::size_t from, int left, double chosen_sum, int na, int nb,
                  double total, double observed, int64_t* hits) {
  if (left == 0) {
    const double difference = chosen_sum / na - (total - chosen_sum) / nb;
    if (AtLeastAsExtreme(difference, observed)) ++*hits;
    return;
  }
  for (std::size_t i = from; i + static_cast<std::size_t>(left) <= values.size(); ++i) {
    CountSubsets(values, i + 1, left - 1, chosen_sum + values[i], na, nb, total, observed, hits);
  }
}

}  // namespace

PermutationTest TwoSamplePermutationTest(const std::vector<double>& a_samples, const std::vector<double>& b_samples,
                                         int64_t max_exact, int64_t draws, uint64_t seed) {
  const std::vector<double> a = Finite(a_samples), b = Finite(b_samples);
  const int na = static_cast<int>(a.size()), nb = static_cast<int>(b.size());
  if (na == 0 || nb == 0) return {std::numeric_limits<double>::quiet_NaN(), 0, true, 1};
  std::vector<double> pooled = a;
  pooled.insert(pooled.end(), b.begin(), b.end());
  const double total = std::accumulate(pooled.begin(), pooled.end(), 0.0);
  const double sum_a = std::accumulate(a.begin(), a.end(), 0.0);
  const double observed = sum_a / na - (total - sum_a) / nb;
  const double count = Choose(na + nb, na);
  PermutationTest out;
  int64_t hits = 0;
  if (count <= static_cast<double>(max_exact)) {
    CountSubsets(pooled, 0, na, 0, na, nb, total, observed, &hits);
    out.relabelings = static_cast<int64_t>(std::llround(count));
    out.p = static_cast<double>(hits) / count;
    out.smallest_p = (na == nb ? 2 : 1) / count;
    return out;
  }
  std::mt19937_64 rng(seed);
  for (int64_t d = 0; d < draws; ++d) {
    // A random labeling: the first na of a partial Fisher-Yates shuffle.
    double chosen = 0;
    for (int i = 0; i < na; ++i) {
      std::uniform_int_distribution<std::size_t> pick(static_cast<std::size_t>(i), pooled.size() - 1);
      std::swap(pooled[static_cast<std::size_t>(i)], pooled[pick(rng)]);
      chosen += pooled[static_cast<std::size_t>(i)];
    }
    if (AtLeastAsExtreme(chosen / na - (total - chosen) / nb, observed)) ++hits;
  }
  out.exact = false;
  out.relabelings = draws;
  out.p = static_cast<double>(1 + hits) / static_cast<double>(1 + draws);
  out.smallest_p = 1.0 / static_cast<double>(1 + draws);
  return out;
}

PermutationTest PairedPermutationTest(const std::vector<double>& differences, int64_t max_exact, int64_t draws,
                                      uint64_t seed) {
  const std::vector<double> d = Finite(differences);
  const int n = static_cast<int>(d.size());
  if (n == 0) return {std::numeric_limits<double>::quiet_NaN(), 0, true, 1};
  const double observed = std::accumulate(d.begin(), d.end(), 0.0);
  PermutationTest out;
  int64_t hits = 0;
  if (n < 62 && (int64_t{1} << n) <= max_exact) {
    const int64_t count = int64_t{1} << n;
    for (int64_t signs = 0; signs < count; ++signs) {
      double sum = 0;
      for (int i = 0; i < n; ++i)
        sum += (signs >> i & 1) ? -d[static_cast<std::size_t>(i)] : d[static_cast<std::size_t>(i)];
      if (AtLeastAsExtreme(sum, observed)) ++hits;
    }
    out.relabelings = count;
    out.p = static_cast<double>(hits) / static_cast<double>(count);
    out.smallest_p = 2.0 / static_cast<double>(count);
    return out;
  }
  std::mt19937_64 rng(seed);
  std::bernoulli_distribution flip(0.5);
  for (int64_t k = 0; k < draws; ++k) {
    double sum = 0;
    for (double v : d) sum += flip(rng) ? -v : v;
    if (AtLeastAsExtreme(sum, observed)) ++hits;
  }
  out.exact = false;
  out.relabelings = draws;
  out.p = static_cast<double>(1 + hits) / static_cast<double>(1 + draws);
  out.smallest_p = 1.0 / static_cast<double>(1 + draws);
  return out;
}

}  // namespace cfsnav::stats
