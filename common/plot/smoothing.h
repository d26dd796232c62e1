// The charts' smoothing of noisy training curves. Pure functions; thread-safe. (The intervals
// of the bands and whiskers are common/stats/intervals.h's.)
#pragma once

#include <vector>

namespace cfsnav::plot {

// TensorBoard's smoothing: an exponential moving average with `weight` in [0, 1) (0: none),
// debiased at the start (the first values are not pulled towards 0). Non-finite values are
// skipped and come out as NaN.
std::vector<double> SmoothEma(const std::vector<double>& values, double weight);

}  // namespace cfsnav::plot
