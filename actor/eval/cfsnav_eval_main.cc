// cfsnav-eval: a trained policy on the paper's test scenarios (actor/eval/evaluate.h).
//   build/bin/cfsnav-eval --checkpoint RUN_DIR_OR_FILE [--compare OTHER] [--scenario NAME | --suite paper|FILE]
//       [--episodes M] [--seed S] [--jobs J] [--trajectories K] [--out DIR] [--label A --label B]
//       [--stochastic] [--every-checkpoint]
// Each checkpoint is evaluated with the config it was trained with (or --config's, which must
// have the same network), --set overrides applied to it. Prints the paper's rows (tables for
// a suite), writes results.json, results.csv and the first K episodes' trajectories as PNG.
// --every-checkpoint takes run directories and evaluates every checkpoint they hold, oldest
// first (a row each, no tables or trajectories), and draws success and SPL against updates in
// checkpoints.png: which checkpoint to take, and how much the policy moves between them.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <thread>

#include <spdlog/spdlog.h>

#include "actor/env/scene_view.h"
#include "actor/env/scenes/scene.h"
#include "actor/eval/checkpoint_policy.h"
#include "actor/eval/evaluate.h"
#include "actor/eval/report.h"
#include "common/checkpoint/checkpoint_store.h"
#include "common/config/config_cli.h"
#include "common/config/config_loader.h"
#include "common/plot/curves_plot.h"

namespace {

using namespace cfsnav;
namespace fs = std::filesystem;

// "paper" is configs/paper/suite.pbtxt; anything else is a file.
Expected<actor::eval::EvalSuite> LoadSuite(const std::string& name) {
  const std::string path = name == "paper" ? "configs/paper/suite.pbtxt" : name;
  actor::eval::EvalSuite suite;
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

Status WriteTrajectories(const actor::eval::ScenarioResult& r, const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return InvalidArgument(dir.string() + ": " + ec.message());
  for (const actor::eval::Trajectory& t : r.trajectories) {
    actor::env::SceneDrawing d;
    const auto& env = t.config.env();
    d.arena = {env.arena_x(), env.arena_y(), env.arena_z()};
    d.obstacles = t.obstacles;
    d.starts = t.starts;
    d.goals = t.goals;
    d.paths = t.paths;
    d.collided = t.collided;
    int arrived = 0, collided = 0;
    for (std::size_t i = 0; i < t.paths.size(); ++i) arrived += t.arrived[i], collided += t.collided[i];
    d.title = r.scenario + ", episode " + std::to_string(t.episode) + ": " + std::to_string(arrived) + " of " +
              std::to_string(t.paths.size()) + " arrived, " + std::to_string(collided) + " collided (x)";
    for (actor::env::View view : actor::env::kAllViews) {
      const fs::path png = dir / ("episode" + std::to_string(t.episode) + "-" + actor::env::ViewName(view) + ".png");
      CFSNAV_RETURN_IF_ERROR(actor::env::WriteSceneView(d, view, png.string()));
    }
  }
  return Status::Ok();
}

// What every evaluation of a policy shares; one checkpoint is evaluated on every scenario of
// `suite` (scenarios that come to the same environment once).
struct EvalSettings {
  const actor::eval::EvalSuite* suite;
  int jobs = 1, trajectories = 0;
  bool stochastic = false;
  fs::path out_dir;
};

Expected<actor::eval::PolicyResults> EvaluateCheckpoint(const EvalSettings& s, const actor::eval::CheckpointPolicy& p,
                                                        const config::Config& cfg, const std::string& label) {
  actor::eval::PolicyResults r;
  r.checkpoint = p.source;
  r.updates = p.updates;
  r.stochastic = s.stochastic;
  r.label = label;
  std::map<std::string, std::string> evaluated;  // env bytes -> scenario
  for (const auto& table : s.suite->table()) {
    for (const auto& column : table.column()) {
      if (r.by_scenario.count(column.scenario())) continue;
      CFSNAV_ASSIGN_OR_RETURN(const config::Config scenario_cfg, actor::eval::ScenarioConfig(cfg, column.scenario()));
      const std::string key = scenario_cfg.env().SerializeAsString();
      if (const auto same = evaluated.find(key); same != evaluated.end()) {
        r.by_scenario[column.scenario()] = r.by_scenario[same->second];
        continue;
      }
      const actor::eval::EvalRequest request{cfg,           column.scenario(),   p.policy,
                                             p.fingerprint, s.suite->episodes(), s.suite->seed(),
                                             s.jobs,        s.trajectories,      s.stochastic};
      CFSNAV_ASSIGN_OR_RETURN(actor::eval::ScenarioResult result,
                              actor::eval::EvaluateScenario(request, [&](int done, int total) {
                                DrawProgress(r.label + " " + column.scenario(), done, total);
                              }));
      if (s.trajectories > 0) {
        CFSNAV_RETURN_IF_ERROR(WriteTrajectories(result, s.out_dir / FileSafe(r.label) / FileSafe(column.scenario())));
      }
      std::printf("%-10s %8lld updates  %-28s %s  (%d UAV-episodes, %.0f s)\n", r.label.c_str(),
                  static_cast<long long>(r.updates), column.scenario().c_str(),
                  actor::eval::PaperCells(result.summary).c_str(), result.summary.uavs, result.seconds);
      std::fflush(stdout);
      evaluated[key] = column.scenario();
      r.by_scenario[column.scenario()] = std::move(result);
    }
  }
  return r;
}

// checkpoints.png: success and SPL (%) of each run's checkpoints against their update counts.
Status WriteCheckpointCurves(const std::vector<actor::eval::PolicyResults>& results, const std::string& scenario,
                             bool stochastic, const fs::path& path) {
  plot::MetricsColumns columns;
  std::vector<std::string> success, spl;
  for (const actor::eval::PolicyResults& r : results) {
    const actor::env::MetricsSummary& m = r.by_scenario.at(scenario).summary;
    const std::string s = r.label + " success %", l = r.label + " SPL %";
    if (!columns.count(s)) success.push_back(s), spl.push_back(l);
    columns[s].emplace_back(static_cast<double>(r.updates), 100.0 * m.success_rate);
    columns[l].emplace_back(static_cast<double>(r.updates), 100.0 * m.spl);
  }
  const std::string policy = stochastic ? "stochastic" : "deterministic";
  return plot::WriteCurves(columns, {{"success % (" + policy + ")", success}, {"SPL % (" + policy + ")", spl}},
                           "every checkpoint on " + scenario, path.string());
}

}  // namespace

int main(int argc, char** argv) {
  FlagParser flags("cfsnav-eval", "Evaluate trained policies on the paper's scenarios.");
  CommonFlags common;
  AddCommonFlags(&flags, &common);
  std::string checkpoint, compare, scenario, suite_name, out_dir = "eval";
  std::vector<std::string> labels;
  bool stochastic = false, every_checkpoint = false;
  int64_t episodes = 0, seed = -1, jobs = std::max(1u, std::thread::hardware_concurrency()), trajectories = 1;
  flags.AddString("checkpoint", &checkpoint, "checkpoint file or run directory (its newest valid checkpoint)");
  flags.AddString("compare", &compare, "a second checkpoint, evaluated the same way; deltas are printed");
  flags.AddString("scenario", &scenario, "one scenario, e.g. forest/cylinder:4/circle/uavs:10 (default playground)");
  flags.AddString("suite", &suite_name, "paper (configs/paper/suite.pbtxt) or a suite file: every table");
  flags.AddInt("episodes", &episodes, "episodes per scenario (default: the suite's, else 20)");
  flags.AddInt("seed", &seed, "evaluation seed (default: the suite's, else 1)");
  flags.AddInt("jobs", &jobs, "worker processes (default: one per core)");
  flags.AddInt("trajectories", &trajectories, "episodes per scenario drawn as PNG (default 1)");
  flags.AddString("out", &out_dir, "output directory (default eval)");
  flags.AddBool("stochastic", &stochastic, "sample actions as in training instead of taking the mean action");
  flags.AddBool("every-checkpoint", &every_checkpoint,
                "every checkpoint of the run directories given, on one scenario, drawn in checkpoints.png");
  flags.AddRepeated("label", &labels, "names of the policies in the tables, in order (default: checkpoint names)");
  // The config a checkpoint is evaluated with: --config's, else the one it was trained with.
  const auto config_of = [&](const actor::eval::CheckpointPolicy& p) -> Expected<config::Config> {
    if (!common.config_path.empty()) return LoadConfigFile(common.config_path);
    return p.config;
  };
  const auto checkpoint_config = [&](const std::string& path) -> Expected<config::Config> {
    CFSNAV_ASSIGN_OR_RETURN(const actor::eval::CheckpointPolicy p, actor::eval::LoadCheckpointPolicy(path));
    return config_of(p);
  };
  MainSpec spec{
      "eval", &flags, &common, nullptr, [&](const config::Config&) -> Status {
        if (!scenario.empty() && !suite_name.empty()) return InvalidArgument("--scenario and --suite: give one");
        if (every_checkpoint && !suite_name.empty()) {
          return InvalidArgument("--every-checkpoint and --suite: give --scenario (one scenario per checkpoint)");
        }
        if (episodes < 0 || jobs < 1 || trajectories < 0) {
          return InvalidArgument("--episodes, --jobs, --trajectories: must be positive (got " +
                                 std::to_string(episodes) + ", " + std::to_string(jobs) + ", " +
                                 std::to_string(trajectories) + ")");
        }
        actor::eval::EvalSuite suite;
        if (!suite_name.empty()) {
          CFSNAV_ASSIGN_OR_RETURN(suite, LoadSuite(suite_name));
        } else {
          auto* table = suite.add_table();
          table->set_title("Evaluation");
          auto* column = table->add_column();
          column->set_label(scenario.empty() ? "playground" : scenario);
          column->set_scenario(column->label());
        }
        if (episodes > 0) suite.set_episodes(static_cast<int>(episodes));
        if (seed >= 0) suite.set_seed(static_cast<uint64_t>(seed));
        for (auto& table : *suite.mutable_table()) {
          table.set_caption((table.caption().empty() ? "" : table.caption() + "; ") + std::to_string(suite.episodes()) +
                            " episodes per scenario, seed " + std::to_string(suite.seed()) +
                            (stochastic ? ", stochastic policy" : ", deterministic policy"));
        }
        std::vector<std::string> paths = {checkpoint};
        if (!compare.empty()) paths.push_back(compare);
        if (!labels.empty() && labels.size() != paths.size()) {
          return InvalidArgument("--label given " + std::to_string(labels.size()) + " times for " +
                                 std::to_string(paths.size()) + " checkpoint(s)");
        }
        for (std::size_t k = 0; k < paths.size() && every_checkpoint; ++k) {
          if (!fs::is_directory(paths[k])) {
            return InvalidArgument((k == 0 ? "--checkpoint = " : "--compare = ") + paths[k] +
                                   ": --every-checkpoint takes run directories");
          }
        }
        std::error_code ec;
        fs::create_directories(out_dir, ec);
        if (ec) return InvalidArgument("--out = " + out_dir + ": " + ec.message());
        const EvalSettings settings{&suite, static_cast<int>(jobs),
                                    every_checkpoint ? 0 : static_cast<int>(trajectories), stochastic, out_dir};
        std::vector<actor::eval::PolicyResults> results;
        for (std::size_t k = 0; k < paths.size(); ++k) {
          std::string label = labels.empty() ? fs::path(paths[k]).filename().string() : labels[k];
          if (label.empty()) label = paths[k];
          std::vector<std::string> files = {paths[k]};
          if (every_checkpoint) {
            files = checkpoint::CheckpointStore(paths[k], 1).List();
            if (files.empty()) return NotFound("run directory " + paths[k] + ": holds no checkpoint");
          }
          for (const std::string& file : files) {
            Expected<actor::eval::CheckpointPolicy> loaded = actor::eval::LoadCheckpointPolicy(file);
            if (!loaded.ok() && every_checkpoint) {  // as a run directory's newest: corrupt ones are skipped
              spdlog::warn("skipped: {}", loaded.status().message());
              continue;
            }
            if (!loaded.ok()) return loaded.status();
            const actor::eval::CheckpointPolicy& p = *loaded;
            CFSNAV_ASSIGN_OR_RETURN(const config::Config cfg, ResolveConfig(common, [&] { return config_of(p); }));
            spdlog::info("{}: {} ({} updates)", label, p.source, p.updates);
            CFSNAV_ASSIGN_OR_RETURN(actor::eval::PolicyResults r, EvaluateCheckpoint(settings, p, cfg, label));
            results.push_back(std::move(r));
          }
        }
        if (results.empty()) return NotFound("--checkpoint = " + checkpoint + ": no valid checkpoint to evaluate");
        if (every_checkpoint) {
          const std::string& name = suite.table(0).column(0).scenario();
          CFSNAV_RETURN_IF_ERROR(
              WriteCheckpointCurves(results, name, stochastic, fs::path(out_dir) / "checkpoints.png"));
        } else {
          std::printf("\n%s", actor::eval::MarkdownTables(suite, results).c_str());
        }
        CFSNAV_RETURN_IF_ERROR(actor::eval::WriteResultsJson((fs::path(out_dir) / "results.json").string(), results));
        CFSNAV_RETURN_IF_ERROR(actor::eval::WriteResultsCsv((fs::path(out_dir) / "results.csv").string(), results));
        spdlog::info("wrote {}/results.json, results.csv and {}", out_dir,
                     every_checkpoint ? "checkpoints.png" : "trajectory PNGs");
        return Status::Ok();
      }};
  spec.source = [&]() -> Expected<config::Config> {
    if (checkpoint.empty()) return InvalidArgument("--checkpoint is required (see --help)");
    return checkpoint_config(checkpoint);
  };
  return RunMain(spec, argc, argv);
}
