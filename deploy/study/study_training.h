// A study's trainings (cfsnav-study's step 2; study_command.h): every planned run not yet at
// max_updates, `parallel` at a time, each a cfsnav-launch on its run directory, DDS domain
// domain_base + its slot, its log in <run_dir>/launch.log. An unfinished run continues from its
// checkpoint and replay. A progress line every 10 s with an ETA. SIGINT/SIGTERM stops the
// running trainings (a rerun continues them). Call from main's thread.
#pragma once

#include <string>
#include <vector>

#include "deploy/study/study_plan.h"

namespace cfsnav::deploy {

// Internal when a training did not finish (naming them) or the study was stopped.
Status TrainRuns(const actor::eval::Study& study, std::vector<StudyRun>* runs, int parallel,
                 const std::string& bin_dir);

}  // namespace cfsnav::deploy
