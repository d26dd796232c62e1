// Means over seeds with their 95 % intervals, each naming the method that made it (study.md and
// study.json print the name):
//   t        Student's t interval of a mean (extra distance, speed; the charts' bands)
//   logit-t  the t interval of the seeds' log-odds, mapped back: an interval for a rate (success,
//            SPL) that stays inside (0, 1) however few the seeds (docs/journal/statistics.md, "Statistics
//            of a study", says why this one)
//   welch-t  the difference of two means, unpaired (Welch-Satterthwaite degrees of freedom)
//   paired-t the mean of paired differences
// Non-finite samples are left out everywhere. Pure functions; thread-safe.
#pragma once

#include <string_view>
#include <vector>

namespace cfsnav::stats {

enum class IntervalMethod { kStudentT, kLogitT, kWelchT, kPairedT };
std::string_view NameOf(IntervalMethod method);

struct MeanInterval {
  double mean = 0, low = 0, high = 0;  // low == high == mean where no interval can be formed
  int n = 0;                           // the samples (for a difference: the smaller side)
  IntervalMethod method = IntervalMethod::kStudentT;
};

// The mean of `samples` with its 95 % t interval; one sample: no interval; none: n = 0, NaNs.
MeanInterval MeanWithInterval(const std::vector<double>& samples);

// One seed's rate: a fraction in [0, 1] measured over `trials` (UAV-episodes).
struct RateSample {
  double rate = 0;
  int trials = 0;
};
// The mean of the seeds' rates with the 95 % logit-t interval. Each seed's rate enters the
// log-odds as (rate * trials + 0.5) / (trials + 1) (the Haldane-Anscombe correction: a seed at
// 0 or 100 % has finite log-odds); the t interval of their mean log-odds, mapped back through
// the logistic function, is the interval. It is an interval for the typical seed's rate on the
// odds scale; the mean printed beside it is the plain mean of the rates, as the paper's tables
// are. Where every seed is at 0 % (or 100 %), the interval is widened to hold that mean, which
// the correction moved it a little past. Seeds with trials <= 0 or a rate outside [0, 1] are left out.
MeanInterval RateWithInterval(const std::vector<RateSample>& seeds);

// mean(a) - mean(b) with Welch's 95 % t interval (no interval when a side has one sample).
MeanInterval DifferenceOfMeans(const std::vector<double>& a, const std::vector<double>& b);

// The mean of paired differences with its 95 % t interval (MeanWithInterval, named paired-t).
MeanInterval MeanOfPairedDifferences(const std::vector<double>& differences);

// `m` with its mean and bounds multiplied by `factor` (fractions to percent).
MeanInterval Scaled(MeanInterval m, double factor);

}  // namespace cfsnav::stats
