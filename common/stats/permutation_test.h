// Exact permutation tests over seeds: the test behind a study's verdicts (actor/eval/
// study_aggregate.h). Under "no difference" the seeds' outcomes are exchangeable, so the p-value
// is the share of relabelings (two samples) or sign flips (pairs) whose mean difference is at
// least as far from 0 as the observed one: its error rate holds at any number of seeds, with no
// assumption on how the outcomes are distributed (a failing seed included). All relabelings are
// enumerated up to `max_exact`; beyond that, `draws` random ones with a fixed seed (the p-value
// (1 + hits) / (1 + draws), valid for a sampled test). Two-sided. Pure functions; thread-safe.
#pragma once

#include <cstdint>
#include <vector>

namespace cfsnav::stats {

struct PermutationTest {
  double p = 0;             // NaN where nothing can be tested (a side without samples)
  int64_t relabelings = 0;  // enumerated or drawn
  bool exact = true;        // false: sampled
  // The smallest p-value this test can give at these sample sizes (2 / relabelings when
  // exact): 5 seeds paired give 2/32 = 0.0625, so they can never reach 0.05.
  double smallest_p = 0;
};

// mean(a) - mean(b) = 0, a and b independent samples (non-finite values left out).
PermutationTest TwoSamplePermutationTest(const std::vector<double>& a, const std::vector<double>& b,
                                         int64_t max_exact = 250000, int64_t draws = 200000, uint64_t seed = 1);

// mean(differences) = 0, each difference's sign exchangeable (paired samples).
PermutationTest PairedPermutationTest(const std::vector<double>& differences, int64_t max_exact = 250000,
                                      int64_t draws = 200000, uint64_t seed = 1);

}  // namespace cfsnav::stats
