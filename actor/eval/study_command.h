// cfsnav-study's command: a study (actor/eval/study.h) from its file to its tables.
//   1. check: the study, every method's config with the study's and its own overrides, the
//      suite, and that the validation seeds are not the suite's (bad input: one line, exit 2)
//   2. train: every (method, seed) run not yet at max_updates, K at a time, each a
//      cfsnav-launch --run-dir <out_dir>/runs/<label>/seed<S> --max-updates B --set seed=S
//      (its log in launch.log there); an unfinished run continues from its checkpoint and
//      replay, a finished one is skipped. A progress line every 10 s with an ETA.
//   3. evaluate: each run's chosen checkpoint (best.pb from its validation, else its newest) on
//      the suite, the results kept per run so that a rerun does not evaluate again
//   4. report: study.json, study.csv, study.md (the paper's numbers beside ours), curves.png
//      (validation and training success over updates, mean over seeds with a 95 % band) and
//      bars.png (success per scenario with 95 % whiskers and the paper's values as markers)
// SIGINT/SIGTERM stops the trainings cleanly (a rerun continues them). Call from main's thread.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "common/util/status.h"

namespace cfsnav::actor::eval {

struct StudyCommand {
  std::string study_file;
  std::optional<int64_t> parallel_runs, domain_base;  // override the study's
  std::string out_dir;                                // overrides the study's when not empty
  bool report_only = false;                           // no training: evaluate and report what is finished
};

Status RunStudyCommand(const StudyCommand& command);

}  // namespace cfsnav::actor::eval
