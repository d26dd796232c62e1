// Evaluation results as people read them: the paper's row (success %, SPL %, extra distance
// mean/std m, average speed mean/std m/s), tables of a suite in markdown with one row per
// evaluated policy (and their delta when two are compared) followed by how the failed
// UAV-episodes ended, and results.json / results.csv (every aggregate, numbers that read back
// exactly) and episodes.jsonl (one line per UAV-episode: policy, scenario, episode, its seed,
// UAV, start, goal, outcome, path length, straight line, flight time and the position at the
// start and after every step: enough to recompute every aggregate; the path length is summed
// over physics sub-steps, so the step positions' polyline is a little shorter).
// Pure functions (the writers touch only the files named); thread-safe.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "actor/eval/evaluate.h"
#include "common/util/status.h"
#include "eval_suite.pb.h"

namespace cfsnav::actor::eval {

// One evaluated policy: a label (e.g. "CFS", "SAC+RAE") and its results by scenario name.
struct PolicyResults {
  std::string label, checkpoint;
  int64_t updates = 0;
  bool stochastic = false;  // actions sampled, not the mean action ("actions": sampled | mean)
  std::map<std::string, ScenarioResult> by_scenario;
};

// "| 95.0 | 90.1 | 0.42 ± 0.31 | 1.21 ± 0.10 |" (no success: extra distance "-").
std::string PaperCells(const env::MetricsSummary& m);
// "| 1.2 | 0.0 | 3.4 | 0.0 | 0.6 | 2.5 |": UAV, obstacle, scenery collision, ground contact,
// left the volume, time-out, in % of all UAV-episodes.
std::string FailureCells(const env::MetricsSummary& m);

// Each table of `suite`: per column (scenario), a row per policy, and with two policies a
// "delta" row (second minus first). One markdown table per suite table.
std::string MarkdownTables(const EvalSuite& suite, const std::vector<PolicyResults>& policies);

// Where cfsnav-eval --out-dir puts them: results.json, results.csv, episodes.jsonl, and the
// charts tables.png (a suite) or checkpoints.png (--every-checkpoint).
struct EvalOutputLayout {
  std::string out_dir;
  std::string ResultsJson() const;
  std::string ResultsCsv() const;
  std::string Episodes() const;
  std::string TablesPlot() const;
  std::string CheckpointsPlot() const;
};

Status WriteResultsJson(const std::string& path, const std::vector<PolicyResults>& policies);
Status WriteResultsCsv(const std::string& path, const std::vector<PolicyResults>& policies);
Status WriteEpisodesJsonl(const std::string& path, const std::vector<PolicyResults>& policies);

}  // namespace cfsnav::actor::eval
