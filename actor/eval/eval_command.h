// cfsnav-eval's command: the checkpoints, scenarios and outputs its flags name, evaluated
// (suite_evaluation.h) and reported (report.h, eval_charts.h) as the binary's header says.
// Each checkpoint is evaluated with the config it was trained with (or --config's, which must
// have the same network), --set overrides applied to it.
// --validate RUN_DIR is the launcher's validation during training: the run's newest checkpoint
// (or --checkpoint's file) on its config's `eval` scenarios, episodes and seed, the result
// appended to RUN_DIR/eval.jsonl (common/metrics/validation_log.h) and the checkpoint copied to
// best.pb when its validation is the best so far (CheckpointStore::WriteBest); a checkpoint
// already in eval.jsonl is not evaluated again. --dry-run only checks the scenarios.
// Call from main's thread only.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "actor/eval/report.h"
#include "common/checkpoint/checkpoint_policy.h"
#include "common/config/config_cli.h"
#include "common/util/flags.h"
#include "common/util/status.h"
#include "config.pb.h"
#include "eval_suite.pb.h"

namespace cfsnav::actor::eval {

struct EvalCommand {
  std::string checkpoint, compare, scenario, suite_name, out_dir = "runs/eval";
  std::string validate;  // a run directory: --validate
  bool dry_run = false;
  std::vector<std::string> labels;
  bool stochastic = false, every_checkpoint = false;
  std::optional<int64_t> episodes, seed;  // default: the suite's, else 20 and 1
  int64_t jobs = 1, trajectories = 1, record_observations = 0;
};

// Registers cfsnav-eval's own flags (the common ones are AddCommonFlags').
void AddEvalFlags(FlagParser* flags, EvalCommand* command);
// The config of --checkpoint (MainSpec::source): --config's, else the one it was trained with.
Expected<config::Config> EvalCommandConfig(const EvalCommand& command, const CommonFlags& common);
Status RunEvalCommand(const EvalCommand& command, const CommonFlags& common);

}  // namespace cfsnav::actor::eval
