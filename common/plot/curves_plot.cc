#include "common/plot/curves_plot.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <string_view>

#include "common/metrics/training_keys.h"
#include "common/plot/smoothing.h"

namespace cfsnav::plot {
namespace {

namespace key = metrics::training;

struct PanelSpec {
  const char* title;
  const char* y_label;
  std::string series;  // a value of the metrics line (training_keys.h), or a family's prefix ending in '*'
  double scale = 1;    // the values are multiplied by it (fractions as %)
};

std::string Family(key::MaskStat stat) { return key::MaskKey(stat, "*"); }

const PanelSpec kTrainingPanels[] = {
    {"episode return (recent episodes)", "return", std::string(key::kEpisodeReturn)},
    {"success rate (recent episodes)", "success (%)", std::string(key::kSuccessRate), 100},
    {"SPL (recent episodes)", "SPL (%)", std::string(key::kSpl), 100},
    {"critic loss", "loss", std::string(key::kCriticLoss)},
    {"actor loss", "loss", std::string(key::kActorLoss)},
    {"reconstruction loss (RAE)", "loss", std::string(key::kReconstructionLoss)},
    {"temperature alpha", "alpha", std::string(key::kAlpha)},
    {"policy entropy", "entropy (nats)", std::string(key::kEntropy)},
    {"mean Q", "Q", std::string(key::kQMean)},
    {"CFS masks: features off", "features off (%)", Family(key::MaskStat::kZeroFraction), 100},
    {"CFS masks: channels with a gradient", "channels (%)", Family(key::MaskStat::kGradFraction), 100},
    {"critic gradient norm (before any clip)", "L2 norm", std::string(key::kCriticGradNorm)},
};

// The names `series` stands for in `runs` (a prefix: every match, in order of appearance).
std::vector<std::string> Names(const std::vector<RunLog>& runs, const std::string& series) {
  if (series.empty() || series.back() != '*') return {series};
  const std::string prefix = series.substr(0, series.size() - 1);
  std::vector<std::string> names;
  for (const RunLog& run : runs) {
    for (const metrics::MetricsRecord& r : run.records) {
      for (const auto& [name, value] : r.values()) {
        if (name.rfind(prefix, 0) == 0 && std::find(names.begin(), names.end(), name) == names.end())
          names.push_back(name);
      }
    }
  }
  return names;
}

Panel MakePanel(const std::vector<RunLog>& runs, const PanelSpec& spec, const CurveOptions& o) {
  Panel p;
  p.title = spec.title;
  p.x.label = o.wall_time ? "wall time (min)" : "updates";
  p.y.label = spec.y_label;
  const std::string series = spec.series;
  const std::vector<std::string> names = Names(runs, series);
  const std::string prefix = series.back() == '*' ? series.substr(0, series.size() - 1) : std::string();
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    for (std::size_t s = 0; s < names.size(); ++s) {
      LineSeries raw;
      for (const metrics::MetricsRecord& record : runs[r].records) {
        const std::optional<double> x = record.Get(o.wall_time ? key::kWallTime : key::kUpdate);
        const std::optional<double> y = record.Get(names[s]);
        if (!x || !y) continue;
        raw.x.push_back(o.wall_time ? *x / 60 : *x);
        raw.y.push_back(*y * spec.scale);
        if (std::isfinite(*y)) lo = std::min(lo, *y * spec.scale), hi = std::max(hi, *y * spec.scale);
      }
      if (raw.x.empty()) continue;
      const int color = static_cast<int>(r * names.size() + s);
      LineSeries smooth{"", raw.x, SmoothEma(raw.y, o.smoothing), false, false, color};
      std::string label = runs.size() > 1 || names.size() == 1 ? runs[r].name : "";
      if (names.size() > 1) label += (label.empty() ? "" : ": ") + names[s].substr(prefix.size());
      smooth.name = label;
      raw.faint = true;
      raw.color = color;
      if (o.smoothing > 0) p.lines.push_back(std::move(raw));
      p.lines.push_back(std::move(smooth));
    }
  }
  // Losses and the temperature span decades as training goes: a log axis keeps them readable.
  p.y.log = lo > 0 && hi / lo >= 100;
  return p;
}

}  // namespace

std::vector<std::string> RunNames(const std::vector<std::string>& run_dirs) {
  const auto name_of = [](const std::string& run, bool with_parent) {
    std::filesystem::path p = std::filesystem::path(run).lexically_normal();
    if (p.filename().empty()) p = p.parent_path();  // a trailing '/'
    const std::string own = p.filename().string(), parent = p.parent_path().filename().string();
    if (own.empty()) return run;
    return !with_parent || parent.empty() ? own : parent + "/" + own;
  };
  std::vector<std::string> names;
  for (const std::string& run : run_dirs) names.push_back(name_of(run, false));
  if (std::set<std::string>(names.begin(), names.end()).size() == names.size()) return names;
  for (std::size_t k = 0; k < run_dirs.size(); ++k) names[k] = name_of(run_dirs[k], true);
  return names;
}

Figure TrainingFigure(const std::vector<RunLog>& runs, const CurveOptions& o) {
  Figure f;
  f.title = "training curves";
  for (const RunLog& r : runs) f.title += (&r == &runs.front() ? ": " : ", ") + r.name;
  for (const PanelSpec& spec : kTrainingPanels) f.panels.push_back(MakePanel(runs, spec, o));
  return f;
}

Figure MaskFigure(const std::vector<RunLog>& runs, const CurveOptions& o) {
  Figure f;
  f.title = "CFS masks: the fraction of features switched off";
  const PanelSpec* zero_fraction =
      std::find_if(std::begin(kTrainingPanels), std::end(kTrainingPanels),
                   [](const PanelSpec& s) { return s.series == Family(key::MaskStat::kZeroFraction); });
  Panel p = MakePanel(runs, *zero_fraction, o);
  p.y.log = false;
  p.y.fixed = true;
  p.y.lo = 0;
  p.y.hi = 100;
  f.panels.push_back(std::move(p));
  f.columns = 1;
  f.panel_width = 720;
  f.panel_height = 420;
  return f;
}

}  // namespace cfsnav::plot
