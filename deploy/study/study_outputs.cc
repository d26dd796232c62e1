#include "deploy/study/study_outputs.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>

#include "actor/eval/run_curves.h"
#include "actor/eval/study_report.h"
#include "common/metrics/run_layout.h"
#include "common/plot/study_plots.h"
#include "common/util/atomic_file.h"

namespace cfsnav::deploy {
namespace {

namespace fs = std::filesystem;
using actor::eval::AnswerMarkdown;
using actor::eval::EvalSuite;
using actor::eval::kStableFloor;
using actor::eval::Median;
using actor::eval::PaperOf;
using actor::eval::PaperResult;
using actor::eval::QualityOf;
using actor::eval::ReadRunCurves;
using actor::eval::ReportCsv;
using actor::eval::ReportJson;
using actor::eval::ReportMarkdown;
using actor::eval::RunCurves;
using actor::eval::RunQuality;
using actor::eval::ScenarioAggregate;
using actor::eval::Study;
using actor::eval::StudyAggregate;
using actor::eval::StudyLayout;
using actor::eval::StudyMethod;
using actor::eval::StudyRunResult;

// Wall time in whole seconds; "-" where no metrics log said (a copy of the results: docs/data).
std::string Seconds(double seconds) {
  return std::isfinite(seconds) ? std::to_string(std::llround(seconds)) : std::string("-");
}

std::string QualityMarkdown(const Study& study, const std::vector<StudyRun>& runs,
                            const std::vector<RunCurves>& curves) {
  std::ostringstream md;
  md << "\n## Time to 90 % and stability\n\n"
     << "Validation (the mean action on the validation seeds) of every run: the first checkpoint at >= 90 % "
        "success, the run's wall time then, and the lowest validation success after it up to 3x that update "
        "count (the target: never below 85 %; 'open' while validations do not reach 3x yet).\n\n"
     << "| Method | Seed | Updates to 90 % | Wall time (s) | Lowest after (%) | Validated up to | Holds |\n"
     << "|---|---|---|---|---|---|---|\n";
  std::string summary;
  for (const StudyMethod& method : study.method()) {
    std::vector<double> updates, seconds;
    int reached = 0, n = 0;
    for (std::size_t k = 0; k < runs.size(); ++k) {
      if (runs[k].method != &method) continue;
      ++n;
      const RunQuality q = QualityOf(curves[k]);
      if (!q.reached) {
        md << "| " << method.label() << " | " << runs[k].seed << " | not reached | | | | |\n";
        continue;
      }
      ++reached;
      updates.push_back(static_cast<double>(q.updates));
      seconds.push_back(q.seconds);
      const bool covered = q.validated_to >= 3 * q.updates;
      const char* holds = q.worst_after < kStableFloor ? "no" : (covered ? "yes" : "open");
      char row[256];
      std::snprintf(row, sizeof(row), "| %s | %llu | %lld | %s | %.1f | %lld | %s |\n", method.label().c_str(),
                    static_cast<unsigned long long>(runs[k].seed), static_cast<long long>(q.updates),
                    Seconds(q.seconds).c_str(), 100 * q.worst_after, static_cast<long long>(q.validated_to), holds);
      md << row;
    }
    char line[256];
    if (reached > 0) {
      std::snprintf(line, sizeof(line), "- %s: %d of %d seeds reached 90 %%; median %.0f updates, %s s.\n",
                    method.label().c_str(), reached, n, Median(updates), Seconds(Median(seconds)).c_str());
    } else {
      std::snprintf(line, sizeof(line), "- %s: none of %d seeds reached 90 %%.\n", method.label().c_str(), n);
    }
    summary += line;
  }
  md << "\n" << summary;
  return md.str();
}

Status WritePlots(const Study& study, const EvalSuite& suite, const std::vector<StudyRun>& runs,
                  const std::vector<RunCurves>& run_curves, const StudyAggregate& aggregate,
                  const StudyLayout& layout) {
  std::vector<plot::SeedCurves> validation, training;
  for (const StudyMethod& method : study.method()) {
    plot::SeedCurves v{method.label(), {}}, t{method.label(), {}};
    for (std::size_t k = 0; k < runs.size(); ++k) {
      if (runs[k].method != &method) continue;
      v.seeds.push_back(run_curves[k].validation);
      t.seeds.push_back(run_curves[k].training);
    }
    validation.push_back(std::move(v));
    training.push_back(std::move(t));
  }
  const plot::Axis updates{"updates"};
  plot::Axis success{"success (%)"};
  success.fixed = true;
  success.lo = 0;
  success.hi = 100;
  plot::Figure curves;
  curves.title = "study " + study.name() + ": mean over seeds, 95 % band";
  curves.columns = 2;
  curves.panels = {
      plot::MeanOverSeedsPanel("validation success (mean action, validation seeds)", updates, success, validation),
      plot::MeanOverSeedsPanel("training success (the actors' recent episodes)", updates, success, training)};
  if (!runs.empty()) CFSNAV_RETURN_IF_ERROR(plot::WriteFigure(curves, layout.CurvesPlot()));

  std::map<std::string, const ScenarioAggregate*> by_scenario;
  for (const ScenarioAggregate& a : aggregate.scenarios) by_scenario[a.scenario] = &a;
  plot::Figure bars;
  bars.title = "success per scenario (95 % logit-t whiskers; markers: the paper)";
  bars.columns = 2;
  for (const auto& table : suite.table()) {
    std::vector<std::string> labels;
    std::vector<plot::CategoryIntervals> methods;
    for (const auto& column : table.column()) labels.push_back(column.label());
    for (int k = 0; k < study.method_size(); ++k) {
      const StudyMethod& method = study.method(k);
      plot::CategoryIntervals c{method.label(), {}, {}};
      bool any_paper = false;
      for (const auto& column : table.column()) {
        c.per_category.push_back(by_scenario.at(column.scenario())->methods[static_cast<std::size_t>(k)].success);
        const PaperResult* paper = PaperOf(column, method);
        c.paper.push_back(paper != nullptr ? paper->success() : std::numeric_limits<double>::quiet_NaN());
        any_paper = any_paper || paper != nullptr;
      }
      if (!any_paper) c.paper.clear();
      methods.push_back(std::move(c));
    }
    bars.panels.push_back(plot::GroupedBarsPanel(table.title(), success, labels, methods));
  }
  return plot::WriteFigure(bars, layout.BarsPlot());
}

}  // namespace

Status WriteStudyReport(const Study& study, const EvalSuite& suite, const std::vector<StudyRun>& runs,
                        const std::vector<StudyRunResult>& results, const StudyAggregate& aggregate,
                        const StudyLayout& layout) {
  CFSNAV_RETURN_IF_ERROR(WriteFileAtomically(layout.JsonReport(), ReportJson(study, results, aggregate)));
  CFSNAV_RETURN_IF_ERROR(WriteFileAtomically(layout.CsvReport(), ReportCsv(aggregate)));
  // Time to 90 % and the curves come from the runs' logs, which a copy of the results alone
  // (docs/data) does not have.
  std::vector<StudyRun> logged;
  std::vector<RunCurves> curves;
  for (const StudyRun& run : runs) {
    if (!fs::exists(metrics::ValidationLogPath(run.dir))) continue;
    logged.push_back(run);
    curves.push_back(ReadRunCurves(run.dir));
  }
  std::string md = ReportMarkdown(study, suite, aggregate);
  md += logged.empty()
            ? "\n(No run logs under " + layout.out_dir + "/runs: time to 90 % and curves.png are left out.)\n"
            : QualityMarkdown(study, logged, curves);
  CFSNAV_RETURN_IF_ERROR(WriteFileAtomically(layout.MarkdownReport(), md));
  CFSNAV_RETURN_IF_ERROR(WriteFileAtomically(layout.AnswerReport(), AnswerMarkdown(study, suite, aggregate)));
  CFSNAV_RETURN_IF_ERROR(WritePlots(study, suite, logged, curves, aggregate, layout));
  std::printf("\n%s\ncfsnav-study: wrote %s, %s, %s, %s, %s%s\n", md.c_str(), layout.JsonReport().c_str(),
              layout.CsvReport().c_str(), layout.MarkdownReport().c_str(), layout.AnswerReport().c_str(),
              logged.empty() ? "" : (layout.CurvesPlot() + " and ").c_str(), layout.BarsPlot().c_str());
  return Status::Ok();
}

}  // namespace cfsnav::deploy
