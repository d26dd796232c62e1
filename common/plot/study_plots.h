// The study's charts (common/plot/chart.h panels, for cfsnav-study's figures): a method's
// curve as the mean over its seeds with a 95 % band, and per-scenario grouped bars, the methods
// side by side, with the intervals the caller made as whiskers and the paper's values as markers.
// Pure functions; thread-safe.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "common/plot/chart.h"
#include "common/stats/intervals.h"

namespace cfsnav::plot {

// One method's curve per seed, as (x, y) points.
struct SeedCurves {
  std::string method;
  std::vector<std::vector<std::pair<double, double>>> seeds;
};
// At every x that each seed of a method has, the mean over seeds (a line) and its 95 % t
// interval (a band), one colour per method.
Panel MeanOverSeedsPanel(const std::string& title, const Axis& x, const Axis& y,
                         const std::vector<SeedCurves>& methods);

// One method's results per category (scenario): its mean over seeds with an interval (a rate's
// logit-t one for success: common/stats/intervals.h), and the paper's value where it gives one
// (non-finite: none).
struct CategoryIntervals {
  std::string method;
  std::vector<stats::MeanInterval> per_category;
  std::vector<double> paper;  // empty: no markers
};
// Bars at the means with the intervals as whiskers; the paper's values as markers on their bars.
Panel GroupedBarsPanel(const std::string& title, const Axis& y, const std::vector<std::string>& categories,
                       const std::vector<CategoryIntervals>& methods);

}  // namespace cfsnav::plot
