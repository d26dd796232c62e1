#include "common/plot/curves_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/metrics/metrics_record.h"

namespace cfsnav::plot {
namespace {

constexpr int kPanelWidth = 420, kPanelHeight = 260, kColumns = 3;

std::vector<std::string> Matching(const MetricsColumns& columns, const std::string& series) {
  if (series.empty() || series.back() != '*')
    return columns.count(series) ? std::vector<std::string>{series} : std::vector<std::string>{};
  std::vector<std::string> out;
  const std::string prefix = series.substr(0, series.size() - 1);
  for (const auto& [name, values] : columns) {
    if (name.rfind(prefix, 0) == 0) out.push_back(name);
  }
  return out;
}

std::string Short(double v) {
  char b[32];
  std::snprintf(b, sizeof(b), std::abs(v) >= 1e4 || (std::abs(v) < 1e-2 && v != 0) ? "%.2e" : "%.3g", v);
  return b;
}

// An update count as people write it: 12000, not 1.20e+04.
std::string Updates(double v) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.0f", v);
  return b;
}

void DrawPanel(cv::Mat* img, cv::Rect area, const Panel& panel, const MetricsColumns& columns) {
  const cv::Scalar black(0, 0, 0), grey(190, 190, 190);
  static const cv::Scalar colours[] = {{200, 80, 20}, {30, 30, 200}, {40, 150, 40}, {160, 40, 160}, {20, 140, 200}};
  cv::putText(*img, panel.title, area.tl() + cv::Point(8, 18), cv::FONT_HERSHEY_SIMPLEX, 0.5, black, 1, cv::LINE_AA);
  const cv::Rect plot(area.x + 58, area.y + 28, area.width - 70, area.height - 58);
  cv::rectangle(*img, plot, grey, 1);
  const std::vector<std::string> names = [&] {
    std::vector<std::string> all;
    for (const std::string& s : panel.series) {
      for (std::string& n : Matching(columns, s)) all.push_back(std::move(n));
    }
    return all;
  }();
  double x_lo = 1e300, x_hi = -1e300, y_lo = 1e300, y_hi = -1e300;
  for (const std::string& n : names) {
    for (const auto& [x, y] : columns.at(n)) {
      if (!std::isfinite(y)) continue;
      x_lo = std::min(x_lo, x), x_hi = std::max(x_hi, x), y_lo = std::min(y_lo, y), y_hi = std::max(y_hi, y);
    }
  }
  if (names.empty() || x_lo > x_hi) {
    cv::putText(*img, "(not in this log)", plot.tl() + cv::Point(10, 30), cv::FONT_HERSHEY_SIMPLEX, 0.45, grey, 1,
                cv::LINE_AA);
    return;
  }
  if (y_hi - y_lo < 1e-12) y_hi = y_lo + 1, y_lo -= 1;
  if (x_hi - x_lo < 1e-12) x_hi = x_lo + 1;
  const auto px = [&](double x, double y) {
    return cv::Point(plot.x + static_cast<int>(std::lround((x - x_lo) / (x_hi - x_lo) * plot.width)),
                     plot.y + plot.height - static_cast<int>(std::lround((y - y_lo) / (y_hi - y_lo) * plot.height)));
  };
  cv::putText(*img, Short(y_hi), {area.x + 4, plot.y + 10}, cv::FONT_HERSHEY_SIMPLEX, 0.38, black, 1, cv::LINE_AA);
  cv::putText(*img, Short(y_lo), {area.x + 4, plot.y + plot.height}, cv::FONT_HERSHEY_SIMPLEX, 0.38, black, 1,
              cv::LINE_AA);
  cv::putText(*img, Updates(x_lo), {plot.x, plot.y + plot.height + 16}, cv::FONT_HERSHEY_SIMPLEX, 0.38, black, 1,
              cv::LINE_AA);
  const std::string right = Updates(x_hi) + " updates";
  cv::putText(*img, right, {plot.x + plot.width - 8 * static_cast<int>(right.size()), plot.y + plot.height + 16},
              cv::FONT_HERSHEY_SIMPLEX, 0.38, black, 1, cv::LINE_AA);
  for (std::size_t k = 0; k < names.size(); ++k) {
    const cv::Scalar c = colours[k % std::size(colours)];
    std::vector<cv::Point> line;
    for (const auto& [x, y] : columns.at(names[k])) {
      if (std::isfinite(y)) line.push_back(px(x, y));
    }
    cv::polylines(*img, line, false, c, 1, cv::LINE_AA);
    if (names.size() > 1) {
      cv::putText(*img, names[k], plot.tl() + cv::Point(6, 14 + 14 * static_cast<int>(k)), cv::FONT_HERSHEY_SIMPLEX,
                  0.38, c, 1, cv::LINE_AA);
    }
  }
}

}  // namespace

Expected<MetricsColumns> ReadMetricsLog(const std::string& path, int* skipped) {
  std::ifstream in(path);
  if (!in) return NotFound(path + ": cannot open metrics log");
  // Top-level numbers only: the per-actor values are not curves.
  MetricsColumns columns;
  int bad = 0;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto record = metrics::MetricsRecord::Parse(line);
    const std::optional<double> update = record.ok() ? record->Get("update") : std::nullopt;
    if (!update || !std::isfinite(*update)) {
      ++bad;
      continue;
    }
    for (const auto& [name, v] : record->values()) columns[name].emplace_back(*update, v);
  }
  if (skipped != nullptr) *skipped = bad;
  if (columns.empty()) return InvalidArgument(path + ": no metrics lines (one JSON object with \"update\" per line)");
  return columns;
}

std::vector<Panel> TrainingPanels() {
  return {{"episode return (recent episodes)", {"episode_return"}},
          {"success rate (recent episodes)", {"success_rate"}},
          {"SPL (recent episodes)", {"spl"}},
          {"critic loss", {"critic_loss"}},
          {"actor loss", {"actor_loss"}},
          {"reconstruction loss (RAE)", {"reconstruction_loss"}},
          {"temperature alpha", {"alpha"}},
          {"policy entropy", {"entropy"}},
          {"CFS mask: fraction of features off", {"cfs_zero_fraction_*"}}};
}

Status WriteCurves(const MetricsColumns& columns, const std::vector<Panel>& panels, const std::string& title,
                   const std::string& path) {
  // Fewer panels than a row holds make a narrower image, not an empty right-hand side.
  const int panel_count = static_cast<int>(panels.size());
  const int columns_used = std::max(1, std::min(kColumns, panel_count));
  const int rows = (panel_count + columns_used - 1) / columns_used;
  cv::Mat img(rows * kPanelHeight + 36, columns_used * kPanelWidth, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(img, title, {10, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const int r = static_cast<int>(k) / columns_used, c = static_cast<int>(k) % columns_used;
    DrawPanel(&img, cv::Rect(c * kPanelWidth, 36 + r * kPanelHeight, kPanelWidth, kPanelHeight), panels[k], columns);
  }
  if (!cv::imwrite(path, img)) return InvalidArgument(path + ": cannot write PNG");
  return Status::Ok();
}

}  // namespace cfsnav::plot
