// A study's report from its aggregate (study_aggregate.h), as cfsnav-study writes it:
//   ReportMarkdown     study.md's tables: per suite table the methods' means with their
//                      intervals beside the paper's values, then each method against the
//                      baseline (difference, interval, permutation p, adjusted p, verdict);
//                      the seeds that fail; the seeds needed (SeedsNeededMarkdown). Every
//                      interval and test is named where it is printed.
//   ReportJson         study.json: the runs' results per scenario (enough to recompute
//                      everything) and the aggregate, each interval with its method
//   ReportCsv          study.csv: one row per scenario and method
//   AnswerMarkdown     answers.md: one table of the scenarios the paper reports, every method
//                      with its four metrics beside the paper's success and SPL and its
//                      difference from the baseline (docs/results.md opens with these)
//   SeedsNeededMarkdown  the seeds per method a difference of statistics.power_difference
//                      points needs (cfsnav-study --power prints it)
//   PaperOf            the paper's result for a method in a suite's column (nullptr: none)
// Pure functions; thread-safe.
#pragma once

#include <string>
#include <vector>

#include "actor/eval/study_aggregate.h"
#include "eval_suite.pb.h"
#include "study.pb.h"

namespace cfsnav::actor::eval {

std::string ReportMarkdown(const Study& study, const EvalSuite& suite, const StudyAggregate& aggregate);
std::string SeedsNeededMarkdown(const StudyAggregate& aggregate);
std::string ReportJson(const Study& study, const std::vector<StudyRunResult>& results, const StudyAggregate& aggregate);
std::string ReportCsv(const StudyAggregate& aggregate);
std::string AnswerMarkdown(const Study& study, const EvalSuite& suite, const StudyAggregate& aggregate);
const PaperResult* PaperOf(const EvalColumn& column, const StudyMethod& method);

}  // namespace cfsnav::actor::eval
