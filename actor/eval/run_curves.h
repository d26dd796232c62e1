// A training run's curves, read from its run directory: the validations (<run_dir>/eval.jsonl,
// success in %), the actors' training success (%, every 100 updates: seeds' lines meet there;
// metrics_every_updates divides it) and the learner's wall time (s), each over updates; and the
// run's quality against the issue-17 target (the validation success first at 90 %, never below
// 85 % after it up to 3x that update count). cfsnav-study and cfsnav-bench-train read runs
// through this. Pure functions over files; thread-safe.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "actor/eval/study.h"

namespace cfsnav::actor::eval {

inline constexpr double kQualityTarget = 0.9, kStableFloor = 0.85;

struct RunCurves {
  // (update, value), later lines replacing earlier ones at the same update (a resumed run goes
  // back to its checkpoint's update).
  std::vector<std::pair<double, double>> validation, training, wall_time;
};

// Empty curves for logs that do not exist; lines that do not parse are passed over.
RunCurves ReadRunCurves(const std::string& run_dir);

// Quality() of the validations at `target`, the wall time taken from the metrics log.
RunQuality QualityOf(const RunCurves& curves, double target = kQualityTarget);

}  // namespace cfsnav::actor::eval
