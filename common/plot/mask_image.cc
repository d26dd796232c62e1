#include "common/plot/mask_image.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "common/metrics/metrics_log.h"
#include "common/plot/curves_plot.h"

namespace cfsnav::plot {
namespace {

// One mask's columns, by update (the newest line of an update wins).
using Columns = std::map<int64_t, const std::vector<double>*>;

Panel MaskPanel(const std::string& title, const Columns& columns) {
  Panel p;
  p.title = title;
  p.x.label = "updates";
  p.y.label = "channel";
  Heatmap h;
  h.label = "mask m";
  // The grid: the smallest step between lines (the learner writes one every mask_every_updates).
  int64_t step = std::numeric_limits<int64_t>::max();
  for (auto it = std::next(columns.begin()); it != columns.end(); ++it)
    step = std::min(step, it->first - std::prev(it)->first);
  if (columns.size() < 2) step = 1;
  const int64_t first = columns.begin()->first, last = columns.rbegin()->first;
  const int64_t cells = (last - first) / step + 1;
  const int64_t stride = (cells + static_cast<int64_t>(kMaxColumns) - 1) / static_cast<int64_t>(kMaxColumns);
  std::size_t channels = 0;
  for (const auto& [update, mask] : columns) channels = std::max(channels, mask->size());
  h.z.assign(channels, {});
  for (std::size_t c = 0; c < channels; ++c) h.y.push_back(static_cast<double>(c));
  for (int64_t update = first; update <= last; update += step * stride) {
    h.x.push_back(static_cast<double>(update));
    const auto found = columns.find(update);
    for (std::size_t c = 0; c < channels; ++c) {
      const bool known = found != columns.end() && c < found->second->size();
      h.z[c].push_back(known ? (*found->second)[c] : std::numeric_limits<double>::quiet_NaN());
    }
  }
  p.heatmap = std::move(h);
  return p;
}

}  // namespace

Expected<std::vector<metrics::MaskSnapshot>> ReadMaskLog(const std::string& path, int* skipped) {
  int bad = 0;
  auto records = metrics::ReadMetricsLog(path, &bad);
  if (!records.ok()) return records.status();
  std::vector<metrics::MaskSnapshot> snapshots;
  for (const metrics::MetricsRecord& record : *records) {
    auto snapshot = metrics::MaskSnapshotOf(record);
    if (snapshot.ok()) {
      snapshots.push_back(std::move(*snapshot));
    } else {
      ++bad;
    }
  }
  if (skipped != nullptr) *skipped = bad;
  if (snapshots.empty()) return InvalidArgument(path + ": no mask lines (common/metrics/mask_log.h)");
  return snapshots;
}

Figure MaskImageFigure(const std::vector<MaskRun>& runs) {
  Figure f;
  f.title = "CFS masks over training (white: closed, blue: open)";
  for (const MaskRun& run : runs) {
    std::vector<std::string> layers;
    std::map<std::string, Columns> by_layer;
    for (const metrics::MaskSnapshot& s : run.snapshots) {
      for (const metrics::MaskColumn& column : s.masks) {
        if (!by_layer.contains(column.layer)) layers.push_back(column.layer);
        by_layer[column.layer][s.update] = &column.value;
      }
    }
    for (const std::string& layer : layers) {
      const Columns& columns = by_layer[layer];
      const std::size_t channels = columns.begin()->second->size();
      f.panels.push_back(
          MaskPanel(run.name + ": " + layer + " mask (" + std::to_string(channels) + " channels)", columns));
    }
  }
  f.columns = 1;
  f.panel_width = 900;
  f.panel_height = 320;
  return f;
}

}  // namespace cfsnav::plot
