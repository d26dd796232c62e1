// cfsnav-stats-check: do a study's intervals and verdicts hold what they claim, at the seed
// counts studies use? Simulated studies, whose truth is known, of two models of a seed's
// success measured over 160 UAV-episodes (binomial):
//   spread   the seeds' log-odds normal around logit(0.9), sd 0.5 (seeds at 80-96 %)
//   failing  as studies see it: a seed fails with probability 0.2 (log-odds around logit(0.35),
//            sd 0.5), the others around logit(0.9), sd 0.3
// For 2, 3, 5 and 10 seeds it prints, per interval of a method's mean success (the old t
// interval of the rates, the old percentile bootstrap over seeds, today's logit-t): how often
// it covers the seeds' mean success and their median, and how often it leaves [0, 100]. Then,
// with two methods drawn from one model (no difference at all), how often each decision calls
// one ahead or behind: the old paired bootstrap over seeds ("beyond the CI") and today's
// two-sample permutation test at 0.05 (given from 5 seeds on). Reported whatever it shows.
//
//   build/bin/cfsnav-stats-check [--studies N] [--seed S]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <random>
#include <vector>

#include "common/stats/intervals.h"
#include "common/stats/permutation_test.h"
#include "common/util/flags.h"

namespace {

using namespace cfsnav;

constexpr int kEpisodes = 160;
constexpr int kBootstrapDraws = 2000;

struct Model {
  const char* name;
  double fail_probability, good_rate, good_sd, fail_rate, fail_sd;
};
constexpr Model kModels[] = {{"spread", 0, 0.9, 0.5, 0, 0}, {"failing", 0.2, 0.9, 0.3, 0.35, 0.5}};

double Logit(double p) { return std::log(p / (1 - p)); }
double Logistic(double x) { return 1 / (1 + std::exp(-x)); }

// A seed's true success rate.
double DrawRate(const Model& m, std::mt19937_64& rng) {
  std::bernoulli_distribution fails(m.fail_probability);
  const bool failed = m.fail_probability > 0 && fails(rng);
  std::normal_distribution<double> log_odds(Logit(failed ? m.fail_rate : m.good_rate), failed ? m.fail_sd : m.good_sd);
  return Logistic(log_odds(rng));
}

// A seed's measured success: its rate over kEpisodes UAV-episodes.
stats::RateSample Measure(double rate, std::mt19937_64& rng) {
  std::binomial_distribution<int> arrived(kEpisodes, rate);
  return {static_cast<double>(arrived(rng)) / kEpisodes, kEpisodes};
}

// The old percentile bootstrap of the mean over seeds (what study.cc did before).
stats::MeanInterval Bootstrap(const std::vector<double>& v, std::mt19937_64& rng) {
  stats::MeanInterval out = stats::MeanWithInterval(v);
  if (v.size() < 2) return out;
  std::uniform_int_distribution<std::size_t> pick(0, v.size() - 1);
  std::vector<double> means(kBootstrapDraws);
  for (double& mean : means) {
    double sum = 0;
    for (std::size_t k = 0; k < v.size(); ++k) sum += v[pick(rng)];
    mean = sum / static_cast<double>(v.size());
  }
  std::sort(means.begin(), means.end());
  out.low = means[static_cast<std::size_t>(0.025 * (kBootstrapDraws - 1))];
  out.high = means[static_cast<std::size_t>(0.975 * (kBootstrapDraws - 1))];
  return out;
}

struct Tally {
  int mean_covered = 0, median_covered = 0, outside = 0;
  void Add(const stats::MeanInterval& m, double mean, double median) {
    mean_covered += m.low <= mean && mean <= m.high;
    median_covered += m.low <= median && median <= m.high;
    outside += m.low < 0 || m.high > 1;
  }
};

}  // namespace

int main(int argc, char** argv) {
  FlagParser flags("cfsnav-stats-check", "Coverage and false verdicts of a study's statistics, on simulated studies.");
  int64_t studies = 2000, seed = 1;
  flags.AddInt("studies", &studies, {10, 1000000}, "simulated studies per model and seed count (default 2000)");
  flags.AddInt("seed", &seed, {0, 1000000}, "the simulation's seed (default 1)");
  if (Status s = flags.Parse(argc, argv); !s.ok() || flags.help_requested()) {
    std::cerr << (s.ok() ? flags.Usage() : s.message() + "\n");
    return s.ok() ? 0 : 2;
  }
  std::mt19937_64 rng(static_cast<uint64_t>(seed));
  std::printf("%lld simulated studies per row; each seed measured over %d UAV-episodes.\n\n",
              static_cast<long long>(studies), kEpisodes);
  std::printf(
      "Intervals of a method's mean success: %% of studies whose interval covers the seeds' mean, covers\n"
      "their median, leaves [0, 100]; for the old t interval of the rates, the old percentile bootstrap\n"
      "over seeds, and today's logit-t\n");
  std::printf(
      "| model | seeds | t: mean | t: median | t: outside | bootstrap: mean | bootstrap: median | bootstrap: "
      "outside | logit-t: mean | logit-t: median | logit-t: outside "
      "|\n|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Model& model : kModels) {
    // The truth: the mean and the median of the seeds' rates, from a million seeds.
    std::vector<double> population(1000000);
    for (double& p : population) p = DrawRate(model, rng);
    double mean = 0;
    for (double p : population) mean += p / static_cast<double>(population.size());
    std::nth_element(population.begin(), population.begin() + population.size() / 2, population.end());
    const double median = population[population.size() / 2];
    for (int n : {2, 3, 5, 10}) {
      Tally t, bootstrap, logit;
      for (int64_t k = 0; k < studies; ++k) {
        std::vector<stats::RateSample> seeds;
        std::vector<double> rates;
        for (int s = 0; s < n; ++s) {
          seeds.push_back(Measure(DrawRate(model, rng), rng));
          rates.push_back(seeds.back().rate);
        }
        t.Add(stats::MeanWithInterval(rates), mean, median);
        bootstrap.Add(Bootstrap(rates, rng), mean, median);
        logit.Add(stats::RateWithInterval(seeds), mean, median);
      }
      const auto cell = [&](const Tally& x) {
        char text[64];
        std::snprintf(text, sizeof(text), "%.1f | %.1f | %.1f", 100.0 * x.mean_covered / studies,
                      100.0 * x.median_covered / studies, 100.0 * x.outside / studies);
        return std::string(text);
      };
      std::printf("| %s (mean %.1f, median %.1f) | %d | %s | %s | %s |\n", model.name, 100 * mean, 100 * median, n,
                  cell(t).c_str(), cell(bootstrap).c_str(), cell(logit).c_str());
      std::fflush(stdout);
    }
  }
  std::printf("\nNo difference at all (both methods from one model): %% of studies that call one ahead or behind\n");
  std::printf(
      "| model | seeds | paired bootstrap excludes 0 (old) | permutation p < 0.05 (today; none below 5 seeds) |\n"
      "|---|---|---|---|\n");
  for (const Model& model : kModels) {
    for (int n : {2, 3, 5, 10}) {
      int old_verdicts = 0, new_verdicts = 0;
      for (int64_t k = 0; k < studies; ++k) {
        std::vector<double> a, b, differences;
        for (int s = 0; s < n; ++s) {
          a.push_back(100 * Measure(DrawRate(model, rng), rng).rate);
          b.push_back(100 * Measure(DrawRate(model, rng), rng).rate);
          differences.push_back(a.back() - b.back());
        }
        const stats::MeanInterval d = Bootstrap(differences, rng);
        old_verdicts += d.low > 0 || d.high < 0;
        if (n >= 5) new_verdicts += stats::TwoSamplePermutationTest(a, b).p < 0.05;
      }
      char today[32] = "none (too few seeds)";
      if (n >= 5) std::snprintf(today, sizeof(today), "%.1f", 100.0 * new_verdicts / studies);
      std::printf("| %s | %d | %.1f | %s |\n", model.name, n, 100.0 * old_verdicts / studies, today);
      std::fflush(stdout);
    }
  }
  return 0;
}
