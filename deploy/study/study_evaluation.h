// A study's evaluations (cfsnav-study's step 3; study_command.h): a run's chosen checkpoint
// (best.pb from its validation, else its newest) on the suite, its result kept in
// <out_dir>/eval/<label>/seed<S>.pbtxt with the checkpoint and the suite's fingerprint, so that
// a rerun does not evaluate it again. Thread-compatible.
#pragma once

#include <string>

#include "deploy/study/study_plan.h"

namespace cfsnav::deploy {

Expected<actor::eval::StudyRunResult> EvaluateRun(const StudyRun& run, const actor::eval::StudyLayout& layout,
                                                  const actor::eval::EvalSuite& suite, int jobs,
                                                  const std::string& bin_dir);

}  // namespace cfsnav::deploy
