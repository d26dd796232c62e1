// cfsnav-study's command: a study (actor/eval/study.h) from its file to its tables, its steps
// each a module of deploy/study/ (plan, training, evaluation, outputs).
//   1. check: the study, every method's config with the study's and its own overrides, the
//      suite, and that the validation seeds are not the suite's (bad input: one line, exit 2)
//   2. train: every (method, seed) run not yet at max_updates, K at a time, each a
//      cfsnav-launch --run-dir <out_dir>/runs/<label>/seed<S> --max-updates B --set seed=S
//      (its log in launch.log there); an unfinished run continues from its checkpoint and
//      replay, a finished one is skipped. A progress line every 10 s with an ETA.
//   3. evaluate: each run's chosen checkpoint (best.pb from its validation, else its newest) on
//      the suite, the results kept per run so that a rerun does not evaluate again
//   4. report: the results aggregated and compared (study_aggregate.h), written as study.json,
//      study.csv, study.md and answers.md (actor/eval/study_report.h: the paper's numbers beside ours, every interval
//      and test named), with time to 90 % from the runs' validations, curves.png (validation
//      and training success over updates, mean over seeds with a 95 % band) and bars.png
//      (success per scenario with 95 % logit-t whiskers and the paper's values as markers)
// --results-only: step 4 alone, from the results kept under out_dir/eval (docs/data holds
// studies as such copies; time to 90 % and curves.png need the runs' logs and are left out
// without them). --power: the seeds-needed table from the kept results, printed; nothing
// is written.
// SIGINT/SIGTERM stops the trainings cleanly (a rerun continues them). Call from main's thread.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "common/util/status.h"

namespace cfsnav::deploy {

struct StudyCommand {
  std::string study_file;
  std::optional<int64_t> parallel_runs, domain_base;  // override the study's
  std::string out_dir;                                // overrides the study's when not empty
  bool report_only = false;                           // no training: evaluate and report what is finished
  bool results_only = false;                          // no training, no evaluation: report the kept results
  bool power = false;                                 // print the seeds needed from the kept results only
  std::optional<double> power_difference;             // overrides statistics.power_difference (points)
};

Status RunStudyCommand(const StudyCommand& command);

}  // namespace cfsnav::deploy
