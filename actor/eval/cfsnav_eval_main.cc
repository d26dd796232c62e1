// cfsnav-eval: a trained policy on the paper's test scenarios (actor/eval/evaluate.h).
//   build/bin/cfsnav-eval --checkpoint RUN_DIR_OR_FILE [--compare OTHER] [--scenario NAME | --suite paper|FILE]
//       [--episodes M] [--seed S] [--jobs J] [--trajectories K] [--out DIR] [--label A --label B]
//       [--stochastic] [--every-checkpoint]
// Each checkpoint is evaluated with the config it was trained with (or --config's, which must
// have the same network), --set overrides applied to it. Prints the paper's rows (tables for
// a suite), writes results.json, results.csv and the first K episodes' trajectories as PNG.
// --every-checkpoint takes run directories and evaluates every checkpoint they hold, oldest
// first (a row each, no tables or trajectories), and draws success and SPL against updates in
// checkpoints.png: which checkpoint to take, and how much the policy moves between them.
// The command itself: actor/eval/eval_command.h.
#include "actor/eval/eval_command.h"
#include "common/config/config_cli.h"

int main(int argc, char** argv) {
  using namespace cfsnav;
  FlagParser flags("cfsnav-eval", "Evaluate trained policies on the paper's scenarios.");
  CommonFlags common;
  AddCommonFlags(&flags, &common);
  actor::eval::EvalCommand command;
  actor::eval::AddEvalFlags(&flags, &command);
  MainSpec spec{"eval", &flags, &common, nullptr,
                [&](const config::Config&) { return actor::eval::RunEvalCommand(command, common); }};
  spec.source = [&] { return actor::eval::EvalCommandConfig(command, common); };
  return RunMain(spec, argc, argv);
}
