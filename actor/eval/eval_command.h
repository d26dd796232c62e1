// cfsnav-eval's command: the checkpoints, scenarios and outputs its flags name, evaluated
// (actor/eval/evaluate.h) and reported (actor/eval/report.h) as the binary's header says.
// Each checkpoint is evaluated with the config it was trained with (or --config's, which must
// have the same network), --set overrides applied to it. Call from main's thread only.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/config/config_cli.h"
#include "common/util/flags.h"
#include "common/util/status.h"
#include "config.pb.h"

namespace cfsnav::actor::eval {

struct EvalCommand {
  std::string checkpoint, compare, scenario, suite_name, out_dir = "runs/eval";
  std::vector<std::string> labels;
  bool stochastic = false, every_checkpoint = false;
  std::optional<int64_t> episodes, seed;  // default: the suite's, else 20 and 1
  int64_t jobs = 1, trajectories = 1;
};

// Registers cfsnav-eval's own flags (the common ones are AddCommonFlags').
void AddEvalFlags(FlagParser* flags, EvalCommand* command);
// The config of --checkpoint (MainSpec::source): --config's, else the one it was trained with.
Expected<config::Config> EvalCommandConfig(const EvalCommand& command, const CommonFlags& common);
Status RunEvalCommand(const EvalCommand& command, const CommonFlags& common);

}  // namespace cfsnav::actor::eval
