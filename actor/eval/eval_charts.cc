#include "actor/eval/eval_charts.h"

#include <algorithm>

#include "actor/env/scene_view.h"
#include "common/plot/chart.h"
#include "common/stats/distributions.h"

namespace cfsnav::actor::eval {

namespace fs = std::filesystem;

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

namespace {

// The Wilson 95 % interval of a success rate over its UAV-episodes, in %.
stats::Interval SuccessInterval(const env::MetricsSummary& m) {
  const stats::Interval ci = stats::WilsonInterval(m.success_rate * m.uavs, m.uavs);
  return {100 * ci.low, 100 * ci.high};
}

}  // namespace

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

}  // namespace cfsnav::actor::eval
