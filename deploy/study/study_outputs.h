// A study's report (cfsnav-study's step 4; study_command.h): the aggregate written as
// study.json, study.csv, study.md (with time to 90 % and stability from the runs' validation
// logs, where there are any), answers.md, curves.png and bars.png (StudyLayout names them;
// actor/eval/study_report.h renders the documents, common/plot/study_plots.h the charts).
// Writes only those files; thread-compatible.
#pragma once

#include <vector>

#include "actor/eval/study_aggregate.h"
#include "deploy/study/study_plan.h"

namespace cfsnav::deploy {

// `runs`: every planned run; those without a validation log are left out of time to 90 % and
// curves.png (a copy of the results alone: docs/data). Prints study.md and what it wrote.
Status WriteStudyReport(const actor::eval::Study& study, const actor::eval::EvalSuite& suite,
                        const std::vector<StudyRun>& runs, const std::vector<actor::eval::StudyRunResult>& results,
                        const actor::eval::StudyAggregate& aggregate, const actor::eval::StudyLayout& layout);

}  // namespace cfsnav::deploy
