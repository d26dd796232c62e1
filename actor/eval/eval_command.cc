#include "actor/eval/eval_command.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <thread>

#include <spdlog/spdlog.h>

#include "actor/env/scene_view.h"
#include "actor/eval/evaluate.h"
#include "actor/eval/report.h"
#include "common/checkpoint/checkpoint_policy.h"
#include "common/checkpoint/checkpoint_store.h"
#include "common/config/config_loader.h"
#include "common/metrics/run_layout.h"
#include "common/metrics/validation_log.h"
#include "common/plot/chart.h"
#include "common/stats/distributions.h"
#include "common/util/atomic_file.h"

namespace cfsnav::actor::eval {
namespace {

namespace fs = std::filesystem;

}  // namespace

Expected<EvalSuite> LoadSuite(const std::string& name) {
  const std::string path = name == "paper" ? "configs/paper/suite.pbtxt" : name;
  EvalSuite suite;
  CFSNAV_RETURN_IF_ERROR(LoadTextProtoFile(path, "suite", &suite));
  if (suite.table_size() == 0) return InvalidArgument(path + ": a suite needs at least one table");
  for (const auto& t : suite.table()) {
    for (const auto& c : t.column()) {
      if (c.scenario().empty())
        return InvalidArgument(path + ": table \"" + t.title() + "\" has a column without a scenario");
    }
  }
  return suite;
}

namespace {

void DrawProgress(const std::string& what, int done, int total) {
  constexpr int kWidth = 30;
  const int filled = total > 0 ? kWidth * done / total : 0;
  std::fprintf(stderr, "\r  %-34s [%s%s] %d/%d episodes", what.c_str(), std::string(filled, '#').c_str(),
               std::string(kWidth - filled, '.').c_str(), done, total);
  if (done == total) std::fprintf(stderr, "\n");
}

std::string FileSafe(std::string s) {
  for (char& c : s) {
    if (c == '/' || c == ':') c = '_';
  }
  return s;
}

Status WriteTrajectories(const ScenarioResult& r, const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return InvalidArgument(dir.string() + ": " + ec.message());
  for (const Trajectory& t : r.trajectories) {
    env::SceneDrawing d;
    const auto& env = t.config.env();
    d.arena = {env.arena_x(), env.arena_y(), env.arena_z()};
    d.background = t.background;
    d.obstacles = t.obstacles;
    d.starts = t.starts;
    d.goals = t.goals;
    d.paths = t.paths;
    int arrived = 0, failed = 0;
    for (const env::Outcome o : t.outcomes) {
      d.failed.push_back(o != env::Outcome::kArrived && o != env::Outcome::kTimeout);
      arrived += o == env::Outcome::kArrived;
      failed += d.failed.back();
    }
    d.title = r.scenario + ", episode " + std::to_string(t.episode) + ": " + std::to_string(arrived) + " of " +
              std::to_string(t.paths.size()) + " arrived, " + std::to_string(failed) +
              " collided, touched the ground or left (x)";
    for (env::View view : env::kAllViews) {
      const fs::path png = dir / ("episode" + std::to_string(t.episode) + "-" + env::ViewName(view) + ".png");
      CFSNAV_RETURN_IF_ERROR(env::WriteSceneView(d, view, png.string()));
    }
  }
  return Status::Ok();
}

// What every evaluation of a policy shares; one checkpoint is evaluated on every scenario of
// `suite` (scenarios that come to the same environment once).
struct EvalSettings {
  const EvalSuite* suite;
  int jobs = 1, trajectories = 0;
  bool stochastic = false;
  fs::path out_dir;
  int record_observations = 0;
};

Expected<PolicyResults> EvaluateCheckpoint(const EvalSettings& s, const checkpoint::CheckpointPolicy& p,
                                           const config::Config& cfg, const std::string& label) {
  PolicyResults r;
  r.checkpoint = p.source;
  r.updates = p.updates;
  r.stochastic = s.stochastic;
  r.label = label;
  std::map<std::string, std::string> evaluated;  // ScenarioWorldKey -> the scenario evaluated in it
  for (const auto& table : s.suite->table()) {
    for (const auto& column : table.column()) {
      if (r.by_scenario.count(column.scenario())) continue;
      CFSNAV_ASSIGN_OR_RETURN(const config::Config scenario_cfg, ScenarioConfig(cfg, column.scenario()));
      const std::string key = ScenarioWorldKey(scenario_cfg);
      if (const auto same = evaluated.find(key); same != evaluated.end()) {
        r.by_scenario[column.scenario()] = r.by_scenario[same->second];
        continue;
      }
      const fs::path scenario_dir = s.out_dir / FileSafe(r.label) / FileSafe(column.scenario());
      const EvalRequest request{cfg,           column.scenario(),     p.policy,
                                p.fingerprint, s.suite->episodes(),   s.suite->seed(),
                                s.jobs,        s.trajectories,        s.stochastic,
                                p.updates,     s.record_observations, (scenario_dir / "observations").string()};
      if (s.record_observations > 0) {
        std::error_code ec;
        fs::create_directories(request.observations_dir, ec);
        if (ec) return InvalidArgument("--out: cannot create " + request.observations_dir + ": " + ec.message());
      }
      CFSNAV_ASSIGN_OR_RETURN(ScenarioResult result, EvaluateScenario(request, [&](int done, int total) {
                                DrawProgress(r.label + " " + column.scenario(), done, total);
                              }));
      if (s.trajectories > 0) {
        CFSNAV_RETURN_IF_ERROR(WriteTrajectories(result, scenario_dir));
      }
      std::printf("%-10s %8lld updates  %-28s %s  (%d UAV-episodes, %.0f s)\n", r.label.c_str(),
                  static_cast<long long>(r.updates), column.scenario().c_str(), PaperCells(result.summary).c_str(),
                  result.summary.uavs, result.seconds);
      std::fflush(stdout);
      evaluated[key] = column.scenario();
      r.by_scenario[column.scenario()] = std::move(result);
    }
  }
  return r;
}

// The Wilson 95 % interval of a success rate over its UAV-episodes, in %.
stats::Interval SuccessInterval(const env::MetricsSummary& m) {
  const stats::Interval ci = stats::WilsonInterval(m.success_rate * m.uavs, m.uavs);
  return {100 * ci.low, 100 * ci.high};
}

// checkpoints.png: success and SPL (%) of each run's checkpoints against their update counts,
// success with the Wilson 95 % interval of its UAV-episodes as a band.
Status WriteCheckpointCurves(const std::vector<PolicyResults>& results, const std::string& scenario, bool stochastic,
                             const fs::path& path) {
  const std::string policy = stochastic ? "stochastic" : "deterministic";
  plot::Panel success, spl;
  success.title = "success, " + policy + " policy (band: 95 % interval)";
  spl.title = "SPL, " + policy + " policy";
  success.x.label = spl.x.label = "updates";
  success.y.label = "success (%)";
  spl.y.label = "SPL (%)";
  success.y.fixed = spl.y.fixed = true;
  success.y.lo = spl.y.lo = 0;
  success.y.hi = spl.y.hi = 100;
  std::vector<std::string> labels;
  for (const PolicyResults& r : results) {
    auto at = std::find(labels.begin(), labels.end(), r.label);
    if (at == labels.end()) {
      const int color = static_cast<int>(labels.size());
      labels.push_back(r.label);
      success.bands.push_back({"", {}, {}, {}, color});
      success.lines.push_back({r.label, {}, {}, false, true, color});
      spl.lines.push_back({r.label, {}, {}, false, true, color});
      at = labels.end() - 1;
    }
    const std::size_t k = static_cast<std::size_t>(at - labels.begin());
    const env::MetricsSummary& m = r.by_scenario.at(scenario).summary;
    const double updates = static_cast<double>(r.updates);
    const stats::Interval ci = SuccessInterval(m);
    success.bands[k].x.push_back(updates);
    success.bands[k].low.push_back(ci.low);
    success.bands[k].high.push_back(ci.high);
    success.lines[k].x.push_back(updates);
    success.lines[k].y.push_back(100 * m.success_rate);
    spl.lines[k].x.push_back(updates);
    spl.lines[k].y.push_back(100 * m.spl);
  }
  plot::Figure figure;
  figure.title = "every checkpoint on " + scenario;
  figure.panels = {std::move(success), std::move(spl)};
  figure.columns = 2;
  return plot::WriteFigure(figure, path.string());
}

// tables.png: a panel per suite table, its scenarios side by side, a bar per policy at its
// success rate with the Wilson 95 % interval of its UAV-episodes as whiskers.
Status WriteTableBars(const EvalSuite& suite, const std::vector<PolicyResults>& results, const fs::path& path) {
  plot::Figure figure;
  figure.title = "success per scenario (whiskers: 95 % interval over UAV-episodes)";
  figure.columns = 2;
  for (const auto& table : suite.table()) {
    plot::Panel panel;
    panel.title = table.title();
    panel.y.label = "success (%)";
    panel.y.fixed = true;
    panel.y.lo = 0;
    panel.y.hi = 100;
    for (const auto& column : table.column()) panel.categories.push_back(column.label());
    for (std::size_t k = 0; k < results.size(); ++k) {
      plot::BarSeries bars{results[k].label, {}, {}, {}, static_cast<int>(k)};
      for (const auto& column : table.column()) {
        const env::MetricsSummary& m = results[k].by_scenario.at(column.scenario()).summary;
        const stats::Interval ci = SuccessInterval(m);
        bars.value.push_back(100 * m.success_rate);
        bars.low.push_back(ci.low);
        bars.high.push_back(ci.high);
      }
      panel.bars.push_back(std::move(bars));
    }
    figure.panels.push_back(std::move(panel));
  }
  return plot::WriteFigure(figure, path.string());
}

// The config a checkpoint is evaluated with: --config's, else the one it was trained with.
Expected<config::Config> ConfigOf(const CommonFlags& common, const checkpoint::CheckpointPolicy& p) {
  if (!common.config_path.empty()) return LoadConfigFile(common.config_path);
  return p.config;
}

}  // namespace

Expected<PolicyResults> EvaluateOnSuite(const EvalSuite& suite, const checkpoint::CheckpointPolicy& policy,
                                        const config::Config& config, const std::string& label, int jobs) {
  const EvalSettings settings{&suite, jobs, 0, false, {}};
  return EvaluateCheckpoint(settings, policy, config, label);
}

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
