// cfsnav-eval: a trained policy on the paper's test scenarios (actor/eval/evaluate.h).
//   build/bin/cfsnav-eval --checkpoint RUN_DIR_OR_FILE [--compare OTHER] [--scenario NAME | --suite paper|FILE]
//       [--episodes M] [--seed S] [--jobs J] [--trajectories K] [--out DIR] [--label A --label B]
// Each checkpoint is evaluated with the config it was trained with (or --config's, which must
// have the same network), --set overrides applied to it. Prints the paper's rows (tables for
// a suite), writes results.json, results.csv and the first K episodes' trajectories as PNG.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <thread>

#include <spdlog/spdlog.h>

#include "actor/eval/checkpoint_policy.h"
#include "actor/eval/evaluate.h"
#include "actor/eval/report.h"
#include "actor/plot/scene_plot.h"
#include "actor/sim/scene.h"
#include "common/config/config_cli.h"
#include "common/config/config_loader.h"

namespace {

using namespace cfsnav;
namespace fs = std::filesystem;

// "paper" is configs/paper/suite.pbtxt; anything else is a file.
Expected<eval::EvalSuite> LoadSuite(const std::string& name) {
  const std::string path = name == "paper" ? "configs/paper/suite.pbtxt" : name;
  eval::EvalSuite suite;
  CFSNAV_RETURN_IF_ERROR(LoadTextProtoFile(path, "suite", &suite));
  if (suite.table_size() == 0) return InvalidArgument(path + ": a suite needs at least one table");
  for (const auto& t : suite.table()) {
    for (const auto& c : t.column()) {
      if (c.scenario().empty()) return InvalidArgument(path + ": table \"" + t.title() + "\" has a column without a scenario");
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

Status WriteTrajectories(const eval::ScenarioResult& r, const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return InvalidArgument(dir.string() + ": " + ec.message());
  for (const eval::Trajectory& t : r.trajectories) {
    plot::SceneDrawing d;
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
    for (plot::View view : plot::kAllViews) {
      const fs::path png = dir / ("episode" + std::to_string(t.episode) + "-" + plot::ViewName(view) + ".png");
      CFSNAV_RETURN_IF_ERROR(plot::WriteSceneView(d, view, png.string()));
    }
  }
  return Status::Ok();
}

}  // namespace

int main(int argc, char** argv) {
  FlagParser flags("cfsnav-eval", "Evaluate trained policies on the paper's scenarios.");
  CommonFlags common;
  AddCommonFlags(&flags, &common);
  std::string checkpoint, compare, scenario, suite_name, out_dir = "eval";
  std::vector<std::string> labels;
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
  flags.AddRepeated("label", &labels, "names of the policies in the tables, in order (default: checkpoint names)");
  const auto checkpoint_config = [&](const std::string& path) -> Expected<config::Config> {
    if (!common.config_path.empty()) return LoadConfigFile(common.config_path);
    CFSNAV_ASSIGN_OR_RETURN(const eval::CheckpointPolicy p, eval::LoadCheckpointPolicy(path));
    return p.config;
  };
  MainSpec spec{"eval", &flags, &common, nullptr, [&](const config::Config&) -> Status {
                  if (!scenario.empty() && !suite_name.empty()) return InvalidArgument("--scenario and --suite: give one");
                  if (episodes < 0 || jobs < 1 || trajectories < 0) {
                    return InvalidArgument("--episodes, --jobs, --trajectories: must be positive (got " +
                                           std::to_string(episodes) + ", " + std::to_string(jobs) + ", " +
                                           std::to_string(trajectories) + ")");
                  }
                  eval::EvalSuite suite;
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
                    table.set_caption((table.caption().empty() ? "" : table.caption() + "; ") +
                                      std::to_string(suite.episodes()) + " episodes per scenario, seed " +
                                      std::to_string(suite.seed()) + ", deterministic policy");
                  }
                  std::vector<std::string> paths = {checkpoint};
                  if (!compare.empty()) paths.push_back(compare);
                  if (!labels.empty() && labels.size() != paths.size()) {
                    return InvalidArgument("--label given " + std::to_string(labels.size()) + " times for " +
                                           std::to_string(paths.size()) + " checkpoint(s)");
                  }
                  std::vector<eval::PolicyResults> results;
                  for (std::size_t k = 0; k < paths.size(); ++k) {
                    CFSNAV_ASSIGN_OR_RETURN(const eval::CheckpointPolicy p, eval::LoadCheckpointPolicy(paths[k]));
                    CFSNAV_ASSIGN_OR_RETURN(const config::Config cfg,
                                            ResolveConfig(common, [&] { return checkpoint_config(paths[k]); }));
                    eval::PolicyResults& r = results.emplace_back();
                    r.checkpoint = p.source;
                    r.updates = p.updates;
                    r.label = labels.empty() ? fs::path(paths[k]).filename().string() : labels[k];
                    if (r.label.empty()) r.label = paths[k];
                    spdlog::info("{}: {} ({} updates)", r.label, p.source, p.updates);
                    // Scenarios that come to the same environment are evaluated once.
                    std::map<std::string, std::string> evaluated;  // env bytes -> scenario
                    for (const auto& table : suite.table()) {
                      for (const auto& column : table.column()) {
                        if (r.by_scenario.count(column.scenario())) continue;
                        CFSNAV_ASSIGN_OR_RETURN(const config::Config scenario_cfg, eval::ScenarioConfig(cfg, column.scenario()));
                        const std::string key = scenario_cfg.env().SerializeAsString();
                        if (const auto same = evaluated.find(key); same != evaluated.end()) {
                          r.by_scenario[column.scenario()] = r.by_scenario[same->second];
                          continue;
                        }
                        eval::EvalRequest request{cfg, column.scenario(), p.policy, p.fingerprint, suite.episodes(),
                                                  suite.seed(), static_cast<int>(jobs), static_cast<int>(trajectories)};
                        CFSNAV_ASSIGN_OR_RETURN(eval::ScenarioResult result,
                                                eval::EvaluateScenario(request, [&](int done, int total) {
                                                  DrawProgress(r.label + " " + column.scenario(), done, total);
                                                }));
                        CFSNAV_RETURN_IF_ERROR(
                            WriteTrajectories(result, fs::path(out_dir) / FileSafe(r.label) / FileSafe(column.scenario())));
                        std::printf("%-10s %-34s %s  (%d UAV-episodes, %.0f s)\n", r.label.c_str(), column.scenario().c_str(),
                                    eval::PaperCells(result.summary).c_str(), result.summary.uavs, result.seconds);
                        std::fflush(stdout);
                        evaluated[key] = column.scenario();
                        r.by_scenario[column.scenario()] = std::move(result);
                      }
                    }
                  }
                  std::printf("\n%s", eval::MarkdownTables(suite, results).c_str());
                  CFSNAV_RETURN_IF_ERROR(eval::WriteResultsJson((fs::path(out_dir) / "results.json").string(), results));
                  CFSNAV_RETURN_IF_ERROR(eval::WriteResultsCsv((fs::path(out_dir) / "results.csv").string(), results));
                  spdlog::info("wrote {}/results.json, results.csv and trajectory PNGs", out_dir);
                  return Status::Ok();
                }};
  spec.source = [&]() -> Expected<config::Config> {
    if (checkpoint.empty()) return InvalidArgument("--checkpoint is required (see --help)");
    return checkpoint_config(checkpoint);
  };
  return RunMain(spec, argc, argv);
}
