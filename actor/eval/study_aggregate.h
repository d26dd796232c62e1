// A study's results over seeds, per scenario and method, and each method against the baseline:
// the statistics that decide a study (docs/journal/statistics.md, "Statistics of a study", says why each).
//   per method   success and SPL (%) with logit-t intervals (never outside [0, 100]), extra
//                distance and speed with t intervals; the median and the worst seed's success;
//                the seeds that fail (success below statistics.failure_fraction x the seed's own
//                success in the reference scenario) as a fraction with its Clopper-Pearson
//                interval
//   against the baseline  success and SPL differences (points) with their intervals (paired-t
//                or welch-t), the exact permutation test's p-value, adjusted over the suite's
//                scenarios (statistics.adjustment), and the verdict: none with fewer than
//                statistics.min_seeds_for_verdict seeds on a side
//   pairing      per compared method, whether pairing by training seed lowered the variance of
//                the differences over the suite by enough to pay for what pairing costs (it
//                decides statistics.pairing AUTO: PairingDecision)
//   seeds needed per scenario, the seeds per method that would detect a difference of
//                statistics.power_difference points at 80 % power, from the measured seed
//                spread (common/stats/power.h)
// Pure functions; thread-safe.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "common/stats/distributions.h"
#include "common/stats/intervals.h"
#include "common/stats/multiple_comparisons.h"
#include "common/stats/permutation_test.h"
#include "common/util/status.h"
#include "eval_suite.pb.h"
#include "study.pb.h"

namespace cfsnav::actor::eval {

enum class Verdict { kTooFewSeeds, kAhead, kBehind, kNoDifference };
std::string_view TextOf(Verdict verdict);

// One method against the baseline on one scenario and one measure (percentage points).
struct Comparison {
  bool paired = false;
  int seeds = 0;                   // paired: the seeds both have; unpaired: the smaller side
  stats::MeanInterval difference;  // paired-t or welch-t
  stats::PermutationTest test;     // p NaN where no verdict is given (too few seeds)
  double p_adjusted = 0;           // over the family of scenarios; NaN with the test's
  // Pearson's r of the paired seeds' outcomes (NaN below 3 pairs or with a constant side).
  double correlation = 0;
  Verdict verdict = Verdict::kTooFewSeeds;
};

struct SeedFailures {
  int failed = 0, seeds = 0;  // of the seeds with a result here and in the reference scenario
  stats::Interval fraction;   // Clopper-Pearson 95 %
};

struct MethodAggregate {
  std::string method;
  int seeds = 0;
  stats::MeanInterval success, spl, extra_distance, speed;  // %, %, m, m/s
  double success_sd = 0;                                    // over seeds, points (NaN below 2)
  double median_success = 0, worst_success = 0;             // %
  uint64_t worst_seed = 0;
  SeedFailures failures;
  bool compared = false;  // false for the baseline
  Comparison success_difference, spl_difference;
};

struct ScenarioAggregate {
  std::string scenario;
  std::vector<MethodAggregate> methods;  // in the study's order
};

// Whether pairing by seed helps one compared method: the variance of its paired differences
// against the variance an unpaired difference would have, summed over the scenarios with 2 or
// more paired seeds (below 1: pairing lowers it). Lowering it is not enough: n pairs leave the
// test n - 1 degrees of freedom where 2n - 2 unpaired seeds have 2n - 2, and the exact paired
// test's smallest p-value is 2 / 2^n (0.0625 at 5 pairs). AUTO pairs where the ratio is below
// the break-even (t(2n - 2) / t(n - 1))^2 of the t tests' critical values and the paired test
// can reach alpha at all.
struct PairingDecision {
  std::string method;
  int pairs = 0;                // the fewest paired seeds of a scenario
  double variance_ratio = 0;    // NaN where no scenario has 2 pairs that spread
  double break_even_ratio = 0;  // NaN below 2 pairs
  bool paired_test_reaches_alpha = false;
  double median_correlation = 0;  // of the scenarios' r
  bool paired = false;            // what the comparisons use
};

struct StudyAggregate {
  StudyStatistics options;                   // the study's, defaults filled in (reference_scenario resolved)
  std::vector<ScenarioAggregate> scenarios;  // every scenario of the suite once, in table order
  std::vector<PairingDecision> pairing;      // one per compared method
  int family_size = 0;                       // the scenarios each adjustment runs over
};

// Over `results` (any order; those of methods or seeds outside the study are left out). Bad
// statistics options (a reference scenario not in the suite) are an InvalidArgument naming them.
Expected<StudyAggregate> Aggregate(const Study& study, const EvalSuite& suite,
                                   const std::vector<StudyRunResult>& results);

struct SeedsNeeded {
  std::string scenario;
  double sd = 0;              // the seeds' standard deviation of success, pooled over methods
  int seeds = 0;              // per method, at alpha; -1: more than 100000
  int seeds_family_wise = 0;  // at alpha / family size (Bonferroni: the suite as one family)
};
// Per scenario with 2 or more seeds for some method.
std::vector<SeedsNeeded> SeedsNeededPerScenario(const StudyAggregate& aggregate);

stats::Adjustment AdjustmentOf(const StudyStatistics& options);

}  // namespace cfsnav::actor::eval
