// A policy evaluated on a suite (idl/eval_suite.proto): every scenario of every table, those
// that come to the same environment once, each by EvaluateScenario's workers (evaluate.h),
// a progress bar on stderr and the paper's row on stdout per scenario. cfsnav-eval and
// cfsnav-study's evaluations both go through it. Call from one thread.
#pragma once

#include <filesystem>
#include <string>

#include "actor/eval/report.h"
#include "common/checkpoint/checkpoint_policy.h"
#include "common/util/status.h"
#include "config.pb.h"
#include "eval_suite.pb.h"
#include "study.pb.h"

namespace cfsnav::actor::eval {

// A suite by name ("paper": configs/paper/suite.pbtxt, else a file), checked: every error names
// the file and the table.
Expected<EvalSuite> LoadSuite(const std::string& name);

struct EvalSettings {
  const EvalSuite* suite;
  int jobs = 1, trajectories = 0;  // trajectories: episodes per scenario drawn (eval_charts.h)
  bool stochastic = false;
  std::filesystem::path out_dir;  // <out_dir>/<label>/<scenario>/: trajectories, observations
  int record_observations = 0;
};

// `policy` with `config` (the scenario applied to it per column) on every scenario of the suite.
Expected<PolicyResults> EvaluateCheckpoint(const EvalSettings& settings, const checkpoint::CheckpointPolicy& policy,
                                           const config::Config& config, const std::string& label);
// The same as cfsnav-study evaluates: no trajectories, no recordings, the mean action.
Expected<PolicyResults> EvaluateOnSuite(const EvalSuite& suite, const checkpoint::CheckpointPolicy& policy,
                                        const config::Config& config, const std::string& label, int jobs);

// A policy's results as a study keeps them (idl/study.proto): its checkpoint and updates, and per
// scenario the UAV-episodes, success, SPL, the extra distance of the arrived (NaN when none
// arrived) and the speed. The method, seed and suite fingerprint are the caller's.
StudyRunResult StudyResultOf(const PolicyResults& results);

}  // namespace cfsnav::actor::eval
