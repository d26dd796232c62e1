// Sample moments over seeds: the mean, the unbiased variance and Pearson's correlation. Only
// finite values count (a pair counts when both are finite). Pure functions; thread-safe.
#pragma once

#include <vector>

namespace cfsnav::stats {

// The finite values of `samples`, in order.
std::vector<double> Finite(const std::vector<double>& samples);

// NaN for no finite value.
double Mean(const std::vector<double>& samples);

// The unbiased sample variance; NaN below 2 finite values.
double Variance(const std::vector<double>& samples);

// Pearson's r of paired values (a and b of one size); NaN below 3 pairs or where a side is
// constant.
double Correlation(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace cfsnav::stats
