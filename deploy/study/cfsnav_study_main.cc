// cfsnav-study: the comparison of methods over seeds in one command (deploy/study/study_command.h).
//   build/bin/cfsnav-study --study configs/study/smoke.pbtxt [--parallel-runs K] [--out-dir DIR]
//       [--domain-base D] [--report-only | --results-only | --power [--power-difference D]]
// Trains every (method, seed) run of the study on the local cluster, K at a time, continuing
// unfinished runs and skipping finished ones; evaluates each run's chosen checkpoint on the
// suite; writes study.json, study.csv, study.md, answers.md, curves.png and bars.png in its out_dir.
// --results-only reports the results kept in out_dir/eval again (no training, no evaluation);
// --power prints the seeds per method a difference needs, from those results.
// Exit code: 0 when done, 1 when a training or evaluation failed (a rerun continues), 2 for bad
// input (the study, a method's config, a run directory of another study).
#include "common/config/config_cli.h"
#include "common/util/logging.h"
#include "deploy/study/study_command.h"

int main(int argc, char** argv) {
  using namespace cfsnav;
  FlagParser flags("cfsnav-study", "Train and evaluate methods over seeds; tables with confidence intervals.");
  deploy::StudyCommand command;
  flags.AddString("study", &command.study_file, "the study file (configs/study/*.pbtxt)");
  flags.AddInt("parallel-runs", &command.parallel_runs, {1, 64}, "trainings at once (default: the study's)");
  flags.AddString("out-dir", &command.out_dir, "output directory (default: the study's out_dir)");
  flags.AddInt("domain-base", &command.domain_base, {0, 229},
               "first DDS domain of the trainings (default: the study's)");
  flags.AddBool("report-only", &command.report_only, "no training: evaluate and report the finished runs");
  flags.AddBool("results-only", &command.results_only,
                "no training, no evaluation: the report from the results kept in out_dir/eval");
  flags.AddBool("power", &command.power,
                "print the seeds per method needed to detect statistics.power_difference points (80 % power), from "
                "the kept results; writes nothing");
  flags.AddDouble("power-difference", &command.power_difference, {0.01, 100},
                  "the difference in points of success the seeds needed are for (default: the study's, 5)");
  CommonFlags common;
  AddCommonFlags(&flags, &common, CommonFlagSet::kLoggingOnly);
  MainSpec spec{"study", &flags, &common, nullptr,
                [&](const config::Config&) { return deploy::RunStudyCommand(command); }};
  spec.source = [] { return Expected<config::Config>(config::Config()); };
  return RunMain(spec, argc, argv);
}
