#include "deploy/study/study_command.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "actor/eval/study.h"
#include "actor/eval/study_aggregate.h"
#include "actor/eval/study_report.h"
#include "actor/eval/suite_evaluation.h"
#include "deploy/study/study_evaluation.h"
#include "deploy/study/study_outputs.h"
#include "deploy/study/study_plan.h"
#include "deploy/study/study_training.h"

namespace cfsnav::deploy {

namespace fs = std::filesystem;
using actor::eval::Aggregate;
using actor::eval::EvalSuite;
using actor::eval::LayoutOf;
using actor::eval::LoadRunResult;
using actor::eval::LoadStudy;
using actor::eval::LoadSuite;
using actor::eval::SeedsNeededMarkdown;
using actor::eval::Study;
using actor::eval::StudyAggregate;
using actor::eval::StudyLayout;
using actor::eval::StudyRunResult;

Status RunStudyCommand(const StudyCommand& c) {
  if (c.study_file.empty()) return InvalidArgument("--study is required (see --help)");
  CFSNAV_ASSIGN_OR_RETURN(Study study, LoadStudy(c.study_file));
  if (c.parallel_runs) study.set_parallel_runs(static_cast<int>(*c.parallel_runs));
  if (c.domain_base) study.set_domain_base(static_cast<int>(*c.domain_base));
  if (!c.out_dir.empty()) study.set_out_dir(c.out_dir);
  if (c.power_difference) study.mutable_statistics()->set_power_difference(*c.power_difference);
  CFSNAV_ASSIGN_OR_RETURN(EvalSuite suite, LoadSuite(study.suite()));
  if (study.has_episodes()) suite.set_episodes(study.episodes());
  const StudyLayout layout = LayoutOf(study);
  CFSNAV_ASSIGN_OR_RETURN(std::vector<StudyRun> runs, PlanRuns(study, layout, suite));
  CFSNAV_RETURN_IF_ERROR(ClaimOutDir(study, layout, /*claim=*/!c.power));
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int parallel = study.parallel_runs() > 0 ? study.parallel_runs() : std::max(1, cores / 2);
  if (study.domain_base() + parallel > 230) {
    return InvalidArgument("parallel_runs = " + std::to_string(parallel) + ": DDS domains from domain_base (" +
                           std::to_string(study.domain_base()) + ") would pass 230");
  }
  const std::string bin_dir = fs::canonical("/proc/self/exe").parent_path().string();
  const bool kept_results_only = c.results_only || c.power;
  if (!c.report_only && !kept_results_only) CFSNAV_RETURN_IF_ERROR(TrainRuns(study, &runs, parallel, bin_dir));

  const int jobs = study.eval_jobs() > 0 ? study.eval_jobs() : cores;
  std::vector<StudyRunResult> results;
  for (const StudyRun& run : runs) {
    if (kept_results_only) {
      const std::string file = layout.ResultFile(run.method->label(), run.seed);
      if (!fs::exists(file)) continue;
      CFSNAV_ASSIGN_OR_RETURN(StudyRunResult kept, LoadRunResult(file, run.method->label(), run.seed));
      results.push_back(std::move(kept));
      continue;
    }
    if (NewestUpdates(run.dir) < study.max_updates()) {
      std::printf("cfsnav-study: %s has not finished its training: left out\n", run.name().c_str());
      continue;
    }
    CFSNAV_ASSIGN_OR_RETURN(StudyRunResult r, EvaluateRun(run, layout, suite, jobs, bin_dir));
    results.push_back(std::move(r));
  }
  if (results.empty()) return FailedPrecondition("no evaluated run in " + layout.out_dir);
  CFSNAV_ASSIGN_OR_RETURN(const StudyAggregate aggregate, Aggregate(study, suite, results));
  if (c.power) {
    std::printf("%s", SeedsNeededMarkdown(aggregate).c_str());
    return Status::Ok();
  }
  return WriteStudyReport(study, suite, runs, results, aggregate, layout);
}

}  // namespace cfsnav::deploy
