// Training curves from learners' metrics logs (<run_dir>/metrics.jsonl, read line by line
// through common/metrics/metrics_record.h), as charts (common/plot/chart.h): each panel one
// quantity, every run overlaid in its own colour, the raw series faint under its smoothing
// (TensorBoard's debiased exponential moving average), log scale where a panel's values span
// two decades or more. TrainingFigure is cfsnav-plot's curves.png; MaskFigure is the paper's
// mask figure (the fraction of each CFS mask's features switched off, against updates).
// Pure functions; thread-safe.
#pragma once

#include <string>
#include <vector>

#include "common/metrics/metrics_record.h"
#include "common/plot/chart.h"
#include "common/util/status.h"

namespace cfsnav::plot {

// The legend's name of each run directory: its own name ("seed1"), or, where two of them
// share one (a study's <method>/seed1 runs), its parent's and its own ("bf16/seed1").
std::vector<std::string> RunNames(const std::vector<std::string>& run_dirs);

struct RunLog {
  std::string name;  // the legend's entry
  std::vector<metrics::MetricsRecord> records;
};

struct CurveOptions {
  double smoothing = 0.6;  // the EMA's weight in [0, 1); 0: none
  bool wall_time = false;  // x: the run's wall time (minutes, across resumes) instead of updates
};

Figure TrainingFigure(const std::vector<RunLog>& runs, const CurveOptions& options);
Figure MaskFigure(const std::vector<RunLog>& runs, const CurveOptions& options);

}  // namespace cfsnav::plot
