#include "actor/eval/suite_evaluation.h"

#include <cstdio>
#include <map>

#include "actor/eval/eval_charts.h"
#include "actor/eval/evaluate.h"
#include "common/config/config_loader.h"

namespace cfsnav::actor::eval {
namespace {

namespace fs = std::filesystem;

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

Expected<PolicyResults> EvaluateOnSuite(const EvalSuite& suite, const checkpoint::CheckpointPolicy& policy,
                                        const config::Config& config, const std::string& label, int jobs) {
  const EvalSettings settings{&suite, jobs, 0, false, {}};
  return EvaluateCheckpoint(settings, policy, config, label);
}

StudyRunResult StudyResultOf(const PolicyResults& r) {
  StudyRunResult out;
  out.set_checkpoint(r.checkpoint);
  out.set_updates(r.updates);
  for (const auto& [name, result] : r.by_scenario) {
    StudyScenarioResult* s = out.add_scenario();
    s->set_scenario(name);
    s->set_uav_episodes(result.summary.uavs);
    s->set_success(result.summary.success_rate);
    s->set_spl(result.summary.spl);
    s->set_extra_distance(env::ExtraDistanceOfArrived(result.summary));
    s->set_speed(result.summary.speed_mean);
  }
  return out;
}

}  // namespace cfsnav::actor::eval
