// The arithmetic behind the charts' smoothing, bands and whiskers. Pure functions; thread-safe.
#pragma once

#include <vector>

namespace cfsnav::plot {

// TensorBoard's smoothing: an exponential moving average with `weight` in [0, 1) (0: none),
// debiased at the start (the first values are not pulled towards 0). Non-finite values are
// skipped and come out as NaN.
std::vector<double> SmoothEma(const std::vector<double>& values, double weight);

struct Interval {
  double low = 0, high = 0;
};
// The Wilson score interval of a success rate (95 % by default); [0, 1] for no trials.
Interval WilsonInterval(double successes, double trials, double z = 1.959963984540054);

// The two-sided 95 % quantile of Student's t with `dof` degrees of freedom (dof >= 1).
double StudentT95(int dof);

struct MeanInterval {
  double mean = 0, low = 0, high = 0;  // low == high == mean for one sample
  int n = 0;
};
// The mean of `samples` with its 95 % t interval (over seeds, for example). Non-finite samples
// are left out; no samples: n = 0 and NaNs.
MeanInterval MeanWithInterval(const std::vector<double>& samples);

}  // namespace cfsnav::plot
