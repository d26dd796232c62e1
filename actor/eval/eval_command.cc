#include "actor/eval/eval_command.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <thread>

#include <spdlog/spdlog.h>

#include "actor/eval/eval_charts.h"
#include "actor/eval/evaluate.h"
#include "actor/eval/report.h"
#include "actor/eval/suite_evaluation.h"
#include "common/checkpoint/checkpoint_policy.h"
#include "common/checkpoint/checkpoint_store.h"
#include "common/config/config_loader.h"
#include "common/metrics/run_layout.h"
#include "common/metrics/validation_log.h"
#include "common/util/atomic_file.h"

namespace cfsnav::actor::eval {
namespace {

namespace fs = std::filesystem;

// The config a checkpoint is evaluated with: --config's, else the one it was trained with.
Expected<config::Config> ConfigOf(const CommonFlags& common, const checkpoint::CheckpointPolicy& p) {
  if (!common.config_path.empty()) return LoadConfigFile(common.config_path);
  return p.config;
}

}  // namespace

void AddEvalFlags(FlagParser* flags, EvalCommand* c) {
  c->jobs = std::max(1u, std::thread::hardware_concurrency());
  flags->AddString("checkpoint", &c->checkpoint, "checkpoint file or run directory (its newest valid checkpoint)");
  flags->AddString("compare", &c->compare, "a second checkpoint, evaluated the same way; deltas are printed");
  flags->AddString("scenario", &c->scenario,
                   "one scenario, e.g. forest/cylinder:4/circle/uavs:10 (default playground)");
  flags->AddString("suite", &c->suite_name, "paper (configs/paper/suite.pbtxt) or a suite file: every table");
  flags->AddInt("episodes", &c->episodes, {1, 1000000}, "episodes per scenario (default: the suite's, else 20)");
  flags->AddInt("seed", &c->seed, {}, "evaluation seed (default: the suite's, else 1)");
  flags->AddInt("jobs", &c->jobs, {1, 1024}, "worker processes (default: one per core)");
  flags->AddInt("trajectories", &c->trajectories, {0, 1000000}, "episodes per scenario drawn as PNG (default 1)");
  flags->AddInt("record-observations", &c->record_observations, {0, 1000000},
                "episodes per scenario whose observations (depth in m, goal, velocity, command; per step and UAV) go "
                "to OUT/LABEL/SCENARIO/observations/episode-K.obs (default 0)");
  flags->AddString("out", &c->out_dir, "output directory (default runs/eval)");
  flags->AddBool("stochastic", &c->stochastic, "sample actions as in training instead of taking the mean action");
  flags->AddBool("every-checkpoint", &c->every_checkpoint,
                 "every checkpoint of the run directories given, on one scenario, drawn in checkpoints.png");
  flags->AddString("validate", &c->validate,
                   "run directory: validate its newest checkpoint (or --checkpoint's) on the config's eval "
                   "section, append to eval.jsonl, keep the best as best.pb");
  flags->AddBool("dry-run", &c->dry_run, "with --validate: only check the eval section's scenarios");
  flags->AddRepeated("label", &c->labels, "names of the policies in the tables, in order (default: checkpoint names)");
}

Expected<config::Config> EvalCommandConfig(const EvalCommand& c, const CommonFlags& common) {
  if (!c.validate.empty() && c.dry_run) {
    if (common.config_path.empty()) return InvalidArgument("--validate --dry-run needs --config");
    return LoadConfigFile(common.config_path);
  }
  if (c.checkpoint.empty() && c.validate.empty()) return InvalidArgument("--checkpoint is required (see --help)");
  CFSNAV_ASSIGN_OR_RETURN(const checkpoint::CheckpointPolicy p,
                          checkpoint::LoadCheckpointPolicy(c.checkpoint.empty() ? c.validate : c.checkpoint));
  return ConfigOf(common, p);
}

namespace {

// The suite --suite names, or one table of the one --scenario; --episodes and --seed applied.
Expected<EvalSuite> SuiteOf(const EvalCommand& c) {
  EvalSuite suite;
  if (!c.suite_name.empty()) {
    CFSNAV_ASSIGN_OR_RETURN(suite, LoadSuite(c.suite_name));
  } else {
    auto* table = suite.add_table();
    table->set_title("Evaluation");
    auto* column = table->add_column();
    column->set_label(c.scenario.empty() ? "playground" : c.scenario);
    column->set_scenario(column->label());
  }
  if (c.episodes) suite.set_episodes(static_cast<int>(*c.episodes));
  if (c.seed) suite.set_seed(static_cast<uint64_t>(*c.seed));
  for (auto& table : *suite.mutable_table()) {
    table.set_caption((table.caption().empty() ? "" : table.caption() + "; ") + std::to_string(suite.episodes()) +
                      " episodes per scenario, seed " + std::to_string(suite.seed()) +
                      (c.stochastic ? ", stochastic policy" : ", deterministic policy"));
  }
  return suite;
}

// The validation scenarios of `eval` as a one-table suite.
EvalSuite ValidationSuite(const config::EvalConfig& eval) {
  EvalSuite suite;
  suite.set_episodes(eval.episodes());
  suite.set_seed(eval.seed());
  auto* table = suite.add_table();
  table->set_title("Validation");
  const std::vector<std::string> scenarios =
      eval.scenarios().empty() ? std::vector<std::string>{"playground"}
                               : std::vector<std::string>(eval.scenarios().begin(), eval.scenarios().end());
  for (const std::string& name : scenarios) {
    auto* column = table->add_column();
    column->set_label(name);
    column->set_scenario(name);
  }
  return suite;
}

Status RunValidation(const EvalCommand& c, const CommonFlags& common) {
  if (!c.compare.empty() || !c.scenario.empty() || !c.suite_name.empty() || c.every_checkpoint) {
    return InvalidArgument(
        "--validate takes its scenarios from the config's eval section: drop --compare, "
        "--scenario, --suite and --every-checkpoint");
  }
  if (c.dry_run) {
    CFSNAV_ASSIGN_OR_RETURN(const config::Config cfg, ResolveConfig(common));
    const EvalSuite suite = ValidationSuite(cfg.eval());
    for (const auto& column : suite.table(0).column()) {
      const auto applied = ScenarioConfig(cfg, column.scenario());
      if (!applied.ok()) return InvalidArgument("eval.scenarios: " + applied.status().message());
    }
    std::printf("validation: %d scenario(s), %d episodes each, seed %llu\n", suite.table(0).column_size(),
                suite.episodes(), static_cast<unsigned long long>(suite.seed()));
    return Status::Ok();
  }
  CFSNAV_ASSIGN_OR_RETURN(const checkpoint::CheckpointPolicy p,
                          checkpoint::LoadCheckpointPolicy(c.checkpoint.empty() ? c.validate : c.checkpoint));
  const std::string log_path = metrics::ValidationLogPath(c.validate);
  const std::vector<metrics::ValidationResult> log = metrics::ReadValidationLog(log_path);
  const metrics::ValidationResult* best = nullptr;
  for (const metrics::ValidationResult& v : log) {
    if (v.update == p.updates) {
      std::printf("validation: %s (%lld updates) is in %s already\n", p.source.c_str(),
                  static_cast<long long>(p.updates), log_path.c_str());
      return Status::Ok();
    }
    if (best == nullptr || metrics::BetterValidation(v, *best)) best = &v;
  }
  CFSNAV_ASSIGN_OR_RETURN(const config::Config cfg, ResolveConfig(common, [&] { return ConfigOf(common, p); }));
  const EvalSuite suite = ValidationSuite(cfg.eval());
  const EvalSettings settings{&suite, cfg.eval().jobs(), 0, false, c.out_dir};
  CFSNAV_ASSIGN_OR_RETURN(const PolicyResults r, EvaluateCheckpoint(settings, p, cfg, "validation"));
  std::vector<env::UavEpisode> all;
  metrics::ValidationResult v;
  for (const auto& [name, result] : r.by_scenario) {
    all.insert(all.end(), result.uavs.begin(), result.uavs.end());
    v.seconds += result.seconds;
  }
  const env::MetricsSummary m = env::Summarise(all);
  v.update = p.updates;
  v.success_rate = m.success_rate;
  v.spl = m.spl;
  v.extra_distance = env::ExtraDistanceOfArrived(m);
  v.speed = m.speed_mean;
  v.uav_episodes = m.uavs;
  const checkpoint::CheckpointStore store(c.validate, 1);
  if (best == nullptr || metrics::BetterValidation(v, *best) || !fs::exists(store.BestPath())) {
    CFSNAV_ASSIGN_OR_RETURN(const std::string bytes, ReadWholeFile(p.source));
    CFSNAV_RETURN_IF_ERROR(store.WriteBest(bytes));
    v.best_update = v.update;
    v.best_success_rate = v.success_rate;
  } else {
    v.best_update = best->update;
    v.best_success_rate = best->success_rate;
  }
  CFSNAV_RETURN_IF_ERROR(metrics::AppendValidation(log_path, v));
  std::printf(
      "validation: %lld updates: success %.1f %%, SPL %.1f %% over %lld UAV-episodes (%.0f s); best: %lld "
      "updates (%.1f %%)\n",
      static_cast<long long>(v.update), 100 * v.success_rate, 100 * v.spl, static_cast<long long>(v.uav_episodes),
      v.seconds, static_cast<long long>(v.best_update), 100 * v.best_success_rate);
  return Status::Ok();
}

}  // namespace

Status RunEvalCommand(const EvalCommand& c, const CommonFlags& common) {
  if (!c.validate.empty()) return RunValidation(c, common);
  if (!c.scenario.empty() && !c.suite_name.empty()) return InvalidArgument("--scenario and --suite: give one");
  if (c.every_checkpoint && !c.suite_name.empty()) {
    return InvalidArgument("--every-checkpoint and --suite: give --scenario (one scenario per checkpoint)");
  }
  CFSNAV_ASSIGN_OR_RETURN(const EvalSuite suite, SuiteOf(c));
  std::vector<std::string> paths = {c.checkpoint};
  if (!c.compare.empty()) paths.push_back(c.compare);
  if (!c.labels.empty() && c.labels.size() != paths.size()) {
    return InvalidArgument("--label given " + std::to_string(c.labels.size()) + " times for " +
                           std::to_string(paths.size()) + " checkpoint(s)");
  }
  for (std::size_t k = 0; k < paths.size() && c.every_checkpoint; ++k) {
    if (!fs::is_directory(paths[k])) {
      return InvalidArgument((k == 0 ? "--checkpoint = " : "--compare = ") + paths[k] +
                             ": --every-checkpoint takes run directories");
    }
  }
  std::error_code ec;
  fs::create_directories(c.out_dir, ec);
  if (ec) return InvalidArgument("--out = " + c.out_dir + ": " + ec.message());
  const EvalSettings settings{&suite,
                              static_cast<int>(c.jobs),
                              c.every_checkpoint ? 0 : static_cast<int>(c.trajectories),
                              c.stochastic,
                              c.out_dir,
                              c.every_checkpoint ? 0 : static_cast<int>(c.record_observations)};
  std::vector<PolicyResults> results;
  for (std::size_t k = 0; k < paths.size(); ++k) {
    std::string label = c.labels.empty() ? fs::path(paths[k]).filename().string() : c.labels[k];
    if (label.empty()) label = paths[k];
    std::vector<std::string> files = {paths[k]};
    if (c.every_checkpoint) {
      files = checkpoint::CheckpointStore(paths[k], 1).List();
      if (files.empty()) return NotFound("run directory " + paths[k] + ": holds no checkpoint");
    }
    for (const std::string& file : files) {
      Expected<checkpoint::CheckpointPolicy> loaded = checkpoint::LoadCheckpointPolicy(file);
      if (!loaded.ok() && c.every_checkpoint) {  // as a run directory's newest: corrupt ones are skipped
        spdlog::warn("skipped: {}", loaded.status().message());
        continue;
      }
      if (!loaded.ok()) return loaded.status();
      const checkpoint::CheckpointPolicy& p = *loaded;
      CFSNAV_ASSIGN_OR_RETURN(const config::Config cfg, ResolveConfig(common, [&] { return ConfigOf(common, p); }));
      spdlog::info("{}: {} ({} updates)", label, p.source, p.updates);
      CFSNAV_ASSIGN_OR_RETURN(PolicyResults r, EvaluateCheckpoint(settings, p, cfg, label));
      results.push_back(std::move(r));
    }
  }
  if (results.empty()) return NotFound("--checkpoint = " + c.checkpoint + ": no valid checkpoint to evaluate");
  const EvalOutputLayout out{c.out_dir};
  if (c.every_checkpoint) {
    const std::string& name = suite.table(0).column(0).scenario();
    CFSNAV_RETURN_IF_ERROR(WriteCheckpointCurves(results, name, c.stochastic, out.CheckpointsPlot()));
  } else {
    std::printf("\n%s", MarkdownTables(suite, results).c_str());
    CFSNAV_RETURN_IF_ERROR(WriteTableBars(suite, results, out.TablesPlot()));
    CFSNAV_RETURN_IF_ERROR(WriteEpisodesJsonl(out.Episodes(), results));
  }
  CFSNAV_RETURN_IF_ERROR(WriteResultsJson(out.ResultsJson(), results));
  CFSNAV_RETURN_IF_ERROR(WriteResultsCsv(out.ResultsCsv(), results));
  spdlog::info(
      "wrote {}, {} and {}", out.ResultsJson(), out.ResultsCsv(),
      c.every_checkpoint ? out.CheckpointsPlot() : out.Episodes() + ", " + out.TablesPlot() + " and trajectory PNGs");
  return Status::Ok();
}

}  // namespace cfsnav::actor::eval
