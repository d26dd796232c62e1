// How many seeds a comparison needs: the sample size of a two-sided two-sample t test at level
// `alpha` with the stated power, from the seeds' standard deviation. The power is the shifted
// central t approximation (power(n) = P(T > t_crit - d) + P(T < -t_crit - d), T with 2n - 2
// degrees of freedom, d = difference / (sd * sqrt(2 / n))), within about a point of the exact
// noncentral t for n >= 3. The permutation test the study uses has about the t test's power at
// these sizes. Pure functions; thread-safe.
#pragma once

namespace cfsnav::stats {

// The power of the test with `seeds` per method.
double PowerOfTwoSampleTest(double sd, double difference, int seeds, double alpha = 0.05);

// The fewest seeds per method (>= 2) whose power reaches `power`; -1 when more than `max_seeds`
// would be needed (or the difference is 0). sd 0: 2.
int SeedsForDifference(double sd, double difference, double alpha = 0.05, double power = 0.8, int max_seeds = 100000);

}  // namespace cfsnav::stats
