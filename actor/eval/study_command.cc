#include "actor/eval/study_command.h"

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>
#include <thread>

#include <google/protobuf/text_format.h>
#include <spdlog/spdlog.h>

#include "actor/eval/eval_command.h"
#include "actor/eval/run_curves.h"
#include "actor/eval/study.h"
#include "actor/eval/study_aggregate.h"
#include "actor/eval/study_report.h"
#include "common/checkpoint/checkpoint_store.h"
#include "common/config/config_cli.h"
#include "common/config/config_loader.h"
#include "common/metrics/metrics_record.h"
#include "common/metrics/run_layout.h"
#include "common/metrics/validation_log.h"
#include "common/plot/study_plots.h"
#include "common/util/atomic_file.h"
#include "common/util/crc32.h"
#include "common/util/stop_signal.h"
#include "common/util/subprocess.h"

namespace cfsnav::actor::eval {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct Run {
  const StudyMethod* method;
  uint64_t seed;
  std::string dir;
  config::Config config;  // the method's, with the study's, its own and the seed's overrides
  std::string name() const { return method->label() + "/seed" + std::to_string(seed); }
};

std::vector<std::string> RunOverrides(const Study& study, const StudyMethod& method, uint64_t seed) {
  std::vector<std::string> sets(study.set().begin(), study.set().end());
  sets.insert(sets.end(), method.set().begin(), method.set().end());
  sets.push_back("seed=" + std::to_string(seed));
  return sets;
}

Expected<std::vector<Run>> PlanRuns(const Study& study, const StudyLayout& layout, const EvalSuite& suite) {
  std::vector<Run> runs;
  for (const StudyMethod& method : study.method()) {
    for (uint64_t seed : study.seeds()) {
      Run run{&method, seed, layout.RunDir(method.label(), seed), {}};
      CommonFlags flags;
      flags.config_path = method.config();
      flags.overrides = RunOverrides(study, method, seed);
      auto resolved = ResolveConfig(flags);
      if (!resolved.ok()) {
        return InvalidArgument("method \"" + method.label() + "\" (" + method.config() +
                               "): " + resolved.status().message());
      }
      run.config = std::move(*resolved);
      if (run.config.eval().every_updates() > 0 && run.config.eval().seed() == suite.seed()) {
        return InvalidArgument("method \"" + method.label() +
                               "\": eval.seed = " + std::to_string(run.config.eval().seed()) +
                               ": the suite's seed; validation episodes must not be the test episodes");
      }
      runs.push_back(std::move(run));
    }
  }
  return runs;
}

// The study that owns out_dir: this one, or a refusal naming the other; `claim`: written there.
Status ClaimOutDir(const Study& study, const StudyLayout& layout, bool claim) {
  if (fs::exists(layout.StudyFile())) {
    Study owner;
    CFSNAV_RETURN_IF_ERROR(LoadTextProtoFile(layout.StudyFile(), "study", &owner));
    if (StudyIdentity(owner) != StudyIdentity(study)) {
      return InvalidArgument(layout.out_dir + ": holds the runs of another study (\"" + owner.name() +
                             "\", other methods or overrides; " + layout.StudyFile() +
                             "): give this study another out_dir");
    }
  }
  if (!claim) return Status::Ok();
  std::error_code ec;
  fs::create_directories(layout.out_dir, ec);
  if (ec) return InvalidArgument("out_dir = " + layout.out_dir + ": " + ec.message());
  std::string text;
  google::protobuf::TextFormat::PrintToString(study, &text);
  return WriteFileAtomically(layout.StudyFile(), text);
}

int64_t NewestUpdates(const std::string& run_dir) {
  const auto files = checkpoint::CheckpointStore(run_dir, 1).List();
  if (files.empty()) return 0;
  return checkpoint::CheckpointStore::UpdatesOfName(files.back()).value_or(0);
}

int64_t LoggedUpdates(const std::string& run_dir) {
  const auto m = metrics::ReadLastMetricsRecord(metrics::MetricsLogPath(run_dir));
  return m.ok() ? static_cast<int64_t>(m->Get("update").value_or(0)) : 0;
}

std::string Duration(double seconds) {
  const int64_t s = static_cast<int64_t>(seconds);
  char text[32];
  std::snprintf(text, sizeof(text), "%lld:%02lld:%02lld", static_cast<long long>(s / 3600),
                static_cast<long long>(s / 60 % 60), static_cast<long long>(s % 60));
  return text;
}

// Step 2: the trainings, K at a time.
Status Train(const Study& study, std::vector<Run>* runs, int parallel, const std::string& bin_dir) {
  const std::atomic<bool>& stop = InstallStopSignal();
  std::vector<Run*> pending;
  int finished = 0;
  for (Run& run : *runs) {
    if (NewestUpdates(run.dir) >= study.max_updates()) {
      ++finished;
    } else {
      pending.push_back(&run);
    }
  }
  const int total = static_cast<int>(runs->size());
  std::printf("cfsnav-study: %d of %d trainings finished, %zu to run, %d at a time\n", finished, total, pending.size(),
              parallel);
  std::fflush(stdout);
  struct Running {
    Run* run;
    int slot;
    Subprocess process;
  };
  std::vector<Running> running;
  std::vector<std::string> failed;
  std::map<Run*, int64_t> at_start;  // updates when this invocation started the run
  const auto began = Clock::now();
  auto last_progress = began;
  std::size_t next = 0;
  // After a stop, only the running trainings are waited for: the pending ones are the rerun's.
  while ((!stop && next < pending.size()) || !running.empty()) {
    while (!stop && next < pending.size() && static_cast<int>(running.size()) < parallel) {
      Run* run = pending[next++];
      std::vector<bool> used(static_cast<std::size_t>(parallel), false);
      for (const Running& r : running) used[static_cast<std::size_t>(r.slot)] = true;
      const int slot = static_cast<int>(std::find(used.begin(), used.end(), false) - used.begin());
      std::error_code ec;
      fs::create_directories(run->dir, ec);
      std::vector<std::string> argv = {
          bin_dir + "/cfsnav-launch",         "--config", run->method->config(), "--run-dir", run->dir, "--max-updates",
          std::to_string(study.max_updates())};
      for (const std::string& set : RunOverrides(study, *run->method, run->seed)) {
        argv.insert(argv.end(), {"--set", set});
      }
      argv.insert(argv.end(), {"--set", "transport.domain_id=" + std::to_string(study.domain_base() + slot), "--set",
                               "dashboard.port=0"});
      auto started = Subprocess::Exec(argv, {.output_file = run->dir + "/launch.log",
                                             .environment = {},
                                             .stop_with_parent = true,
                                             .niceness = 0,
                                             .append_output = true});
      if (!started.ok()) return Internal("cannot start cfsnav-launch: " + started.status().message());
      at_start[run] = LoggedUpdates(run->dir);
      std::printf("cfsnav-study: training %s (from %lld updates, DDS domain %d; log %s/launch.log)\n",
                  run->name().c_str(), static_cast<long long>(NewestUpdates(run->dir)), study.domain_base() + slot,
                  run->dir.c_str());
      std::fflush(stdout);
      running.push_back({run, slot, std::move(*started)});
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    if (stop) {
      for (Running& r : running) r.process.Signal(SIGTERM);
    }
    for (auto it = running.begin(); it != running.end();) {
      const auto exit = it->process.TryWait();
      if (!exit) {
        ++it;
        continue;
      }
      if (exit->clean() && NewestUpdates(it->run->dir) >= study.max_updates()) {
        ++finished;
        std::printf("cfsnav-study: %s finished\n", it->run->name().c_str());
      } else if (!stop) {
        failed.push_back(it->run->name());
        std::printf("cfsnav-study: %s ended with %s before its budget (see %s/launch.log)\n", it->run->name().c_str(),
                    exit->ToString().c_str(), it->run->dir.c_str());
      }
      std::fflush(stdout);
      it = running.erase(it);
    }
    const auto now = Clock::now();
    if (now - last_progress >= std::chrono::seconds(10) && !running.empty()) {
      last_progress = now;
      int64_t gained = 0, remaining = 0;
      std::string states;
      for (Run* run : pending) {
        const int64_t updates = LoggedUpdates(run->dir);
        if (at_start.contains(run)) gained += std::max<int64_t>(0, updates - at_start[run]);
        remaining += std::max<int64_t>(0, study.max_updates() - std::max(updates, NewestUpdates(run->dir)));
      }
      for (const Running& r : running) {
        states += " | " + r.run->name() + " " + std::to_string(LoggedUpdates(r.run->dir)) + "/" +
                  std::to_string(study.max_updates());
      }
      const double seconds = std::chrono::duration<double>(now - began).count();
      const double rate = gained / std::max(seconds, 1e-9);
      std::printf("cfsnav-study: %s | trainings %d/%d done, %zu running%s | %.1f updates/s | ETA %s\n",
                  Duration(seconds).c_str(), finished, total, running.size(), states.c_str(), rate,
                  rate > 0 ? Duration(static_cast<double>(remaining) / rate).c_str() : "-");
      std::fflush(stdout);
    }
  }
  if (stop) return Internal("stopped: rerun the study to continue its trainings");
  if (!failed.empty()) {
    std::string names;
    for (const std::string& n : failed) names += (names.empty() ? "" : ", ") + n;
    return Internal("trainings that did not finish: " + names + " (rerun the study to continue them)");
  }
  return Status::Ok();
}

std::string SuiteFingerprint(const EvalSuite& suite) {
  const std::string bytes = suite.SerializeAsString();
  char hex[16];
  std::snprintf(hex, sizeof(hex), "%08x", Crc32(std::as_bytes(std::span(bytes.data(), bytes.size()))));
  return hex;
}

// Step 3 for one run: its chosen checkpoint on the suite (or the result a run before kept).
Expected<StudyRunResult> EvaluateRun(const Run& run, const StudyLayout& layout, const EvalSuite& suite, int jobs,
                                     const std::string& bin_dir) {
  if (run.config.eval().every_updates() > 0) {
    // The launcher validates the final checkpoint before it ends; one stopped before that left
    // it to here (a validated checkpoint is not evaluated again).
    auto validate = Subprocess::Exec({bin_dir + "/cfsnav-eval", "--validate", run.dir},
                                     {.output_file = run.dir + "/validate.log", .environment = {}});
    if (validate.ok()) (void)validate->Wait(std::chrono::hours(24));
  }
  const checkpoint::CheckpointStore store(run.dir, 1);
  const std::string chosen = fs::exists(store.BestPath()) ? store.BestPath() : run.dir;
  CFSNAV_ASSIGN_OR_RETURN(const checkpoint::CheckpointPolicy p, checkpoint::LoadCheckpointPolicy(chosen));
  const std::string fingerprint = SuiteFingerprint(suite);
  const std::string file = layout.ResultFile(run.method->label(), run.seed);
  if (const auto kept = fs::exists(file) ? LoadRunResult(file, run.method->label(), run.seed)
                                         : Expected<StudyRunResult>(NotFound(file));
      kept.ok() && kept->checkpoint() == p.source && kept->updates() == p.updates &&
      kept->suite_fingerprint() == fingerprint) {
    std::printf("cfsnav-study: %s: evaluated before (%s, %lld updates)\n", run.name().c_str(), p.source.c_str(),
                static_cast<long long>(p.updates));
    return *kept;
  }
  std::printf("cfsnav-study: evaluating %s: %s (%lld updates)\n", run.name().c_str(), p.source.c_str(),
              static_cast<long long>(p.updates));
  std::fflush(stdout);
  CFSNAV_ASSIGN_OR_RETURN(const PolicyResults r, EvaluateOnSuite(suite, p, p.config, run.name(), jobs));
  StudyRunResult out;
  out.set_method(run.method->label());
  out.set_seed(run.seed);
  out.set_checkpoint(p.source);
  out.set_updates(p.updates);
  out.set_suite_fingerprint(fingerprint);
  for (const auto& [name, result] : r.by_scenario) {
    StudyScenarioResult* s = out.add_scenario();
    s->set_scenario(name);
    s->set_uav_episodes(result.summary.uavs);
    s->set_success(result.summary.success_rate);
    s->set_spl(result.summary.spl);
    s->set_extra_distance(env::ExtraDistanceOfArrived(result.summary));
    s->set_speed(result.summary.speed_mean);
  }
  std::error_code ec;
  fs::create_directories(fs::path(file).parent_path(), ec);
  std::string text;
  google::protobuf::TextFormat::PrintToString(out, &text);
  CFSNAV_RETURN_IF_ERROR(WriteFileAtomically(file, text));
  return out;
}

// Wall time in whole seconds; "-" where no metrics log said (a copy of the results: docs/data).
std::string Seconds(double seconds) {
  return std::isfinite(seconds) ? std::to_string(std::llround(seconds)) : std::string("-");
}

std::string QualityMarkdown(const Study& study, const std::vector<Run>& runs, const std::vector<RunCurves>& curves) {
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

Status WritePlots(const Study& study, const EvalSuite& suite, const std::vector<Run>& runs,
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
  CFSNAV_ASSIGN_OR_RETURN(std::vector<Run> runs, PlanRuns(study, layout, suite));
  CFSNAV_RETURN_IF_ERROR(ClaimOutDir(study, layout, /*claim=*/!c.power));
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int parallel = study.parallel_runs() > 0 ? study.parallel_runs() : std::max(1, cores / 2);
  if (study.domain_base() + parallel > 230) {
    return InvalidArgument("parallel_runs = " + std::to_string(parallel) + ": DDS domains from domain_base (" +
                           std::to_string(study.domain_base()) + ") would pass 230");
  }
  const std::string bin_dir = fs::canonical("/proc/self/exe").parent_path().string();
  const bool kept_results_only = c.results_only || c.power;
  if (!c.report_only && !kept_results_only) CFSNAV_RETURN_IF_ERROR(Train(study, &runs, parallel, bin_dir));

  const int jobs = study.eval_jobs() > 0 ? study.eval_jobs() : cores;
  std::vector<StudyRunResult> results;
  for (const Run& run : runs) {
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
  CFSNAV_RETURN_IF_ERROR(WriteFileAtomically(layout.JsonReport(), ReportJson(study, results, aggregate)));
  CFSNAV_RETURN_IF_ERROR(WriteFileAtomically(layout.CsvReport(), ReportCsv(aggregate)));
  // Time to 90 % and the curves come from the runs' logs, which a copy of the results alone
  // (docs/data) does not have.
  std::vector<Run> logged;
  std::vector<RunCurves> curves;
  for (const Run& run : runs) {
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

}  // namespace cfsnav::actor::eval
