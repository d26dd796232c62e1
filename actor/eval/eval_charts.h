// cfsnav-eval's charts: a scenario's trajectories as scene views (top, side), checkpoints.png
// (success and SPL of every checkpoint against its updates, --every-checkpoint) and tables.png
// (a suite's success per scenario), each success with the Wilson 95 % interval of its
// UAV-episodes. Writes only the files named; thread-compatible.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "actor/eval/evaluate.h"
#include "actor/eval/report.h"
#include "common/util/status.h"
#include "eval_suite.pb.h"

namespace cfsnav::actor::eval {

// <dir>/episode<K>-<view>.png for each kept trajectory of the scenario.
Status WriteTrajectories(const ScenarioResult& result, const std::filesystem::path& dir);
// `scenario` of every result, one line per label, against its updates.
Status WriteCheckpointCurves(const std::vector<PolicyResults>& results, const std::string& scenario, bool stochastic,
                             const std::filesystem::path& path);
Status WriteTableBars(const EvalSuite& suite, const std::vector<PolicyResults>& results,
                      const std::filesystem::path& path);

}  // namespace cfsnav::actor::eval
