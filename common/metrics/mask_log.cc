#include "common/metrics/mask_log.h"

#include <charconv>
#include <cmath>
#include <filesystem>

namespace cfsnav::metrics {

std::string MaskLogPath(const std::string& run_dir) {
  return (std::filesystem::path(run_dir) / "cfs_masks.jsonl").string();
}

MetricsRecord MaskRecord(const MaskSnapshot& snapshot) {
  MetricsRecord record;
  record.Set("update", static_cast<double>(snapshot.update));
  for (const MaskColumn& column : snapshot.masks) {
    for (std::size_t k = 0; k < column.value.size(); ++k) {
      record.Set(column.layer + "." + std::to_string(k), column.value[k]);
    }
  }
  return record;
}

Expected<MaskSnapshot> MaskSnapshotOf(const MetricsRecord& record) {
  MaskSnapshot snapshot;
  const std::optional<double> update = record.Get("update");
  if (!update || !std::isfinite(*update) || *update < 0) return InvalidArgument("mask line: no \"update\"");
  snapshot.update = static_cast<int64_t>(*update);
  for (const auto& [name, value] : record.values()) {
    if (name == "update") continue;
    const std::size_t dot = name.rfind('.');
    std::size_t channel = 0;
    const char* digits = name.data() + dot + 1;
    const char* end = name.data() + name.size();
    if (dot == std::string::npos || dot == 0 || digits == end || std::from_chars(digits, end, channel).ptr != end) {
      return InvalidArgument("mask line at update " + std::to_string(snapshot.update) + ": field \"" + name +
                             "\" is not <layer>.<channel>");
    }
    const std::string layer = name.substr(0, dot);
    if (snapshot.masks.empty() || snapshot.masks.back().layer != layer) snapshot.masks.push_back({layer, {}});
    MaskColumn& column = snapshot.masks.back();
    if (channel != column.value.size()) {
      return InvalidArgument("mask line at update " + std::to_string(snapshot.update) + ": field \"" + name +
                             "\" where channel " + std::to_string(column.value.size()) + " was expected");
    }
    column.value.push_back(value);
  }
  return snapshot;
}

}  // namespace cfsnav::metrics
