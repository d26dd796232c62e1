#include "common/plot/study_plots.h"

#include <cmath>
#include <map>

#include "common/stats/intervals.h"

namespace cfsnav::plot {

Panel MeanOverSeedsPanel(const std::string& title, const Axis& x, const Axis& y,
                         const std::vector<SeedCurves>& methods) {
  Panel p;
  p.title = title;
  p.x = x;
  p.y = y;
  for (std::size_t m = 0; m < methods.size(); ++m) {
    const SeedCurves& method = methods[m];
    std::map<double, std::vector<double>> at;  // x -> one value per seed that has it
    for (const auto& seed : method.seeds) {
      for (const auto& [px, py] : seed) at[px].push_back(py);
    }
    const int color = static_cast<int>(m);
    Band band{method.method + " 95 % (" + std::to_string(method.seeds.size()) + " seeds)", {}, {}, {}, color};
    LineSeries mean{method.method, {}, {}, false, false, color};
    for (const auto& [px, values] : at) {
      if (values.size() != method.seeds.size()) continue;  // a point every seed has
      const stats::MeanInterval mi = stats::MeanWithInterval(values);
      mean.x.push_back(px);
      mean.y.push_back(mi.mean);
      band.x.push_back(px);
      band.low.push_back(mi.low);
      band.high.push_back(mi.high);
    }
    p.bands.push_back(std::move(band));
    p.lines.push_back(std::move(mean));
  }
  return p;
}

Panel GroupedBarsPanel(const std::string& title, const Axis& y, const std::vector<std::string>& categories,
                       const std::vector<CategoryIntervals>& methods) {
  Panel p;
  p.title = title;
  p.y = y;
  p.categories = categories;
  for (std::size_t m = 0; m < methods.size(); ++m) {
    const CategoryIntervals& method = methods[m];
    BarSeries bars{method.method, {}, {}, {}, static_cast<int>(m)};
    for (std::size_t c = 0; c < categories.size(); ++c) {
      const stats::MeanInterval mi =
          c < method.per_category.size() ? method.per_category[c] : stats::MeanWithInterval({});
      bars.value.push_back(mi.mean);
      bars.low.push_back(mi.low);
      bars.high.push_back(mi.high);
    }
    p.bars.push_back(std::move(bars));
    if (!method.paper.empty()) {
      Markers paper{method.method + " (paper)", method.paper, static_cast<int>(m)};
      paper.value.resize(categories.size(), std::nan(""));
      p.markers.push_back(std::move(paper));
    }
  }
  return p;
}

}  // namespace cfsnav::plot
