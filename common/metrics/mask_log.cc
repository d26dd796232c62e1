#include "common/metrics/mask_log.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <system_error>

namespace cfsnav::metrics {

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
  // What a metrics line writes back exactly.
  if (!update || !(*update >= 0 && *update < MetricsRecord::kExactIntegers) || *update != std::floor(*update)) {
    return InvalidArgument("mask line: no \"update\" that is a whole number in [0, 2^53)");
  }
  snapshot.update = static_cast<int64_t>(*update);
  for (const auto& [name, value] : record.values()) {
    if (name == "update") continue;
    const std::size_t dot = name.rfind('.');
    const bool named = dot != std::string::npos && dot > 0 && dot + 1 < name.size();
    std::size_t channel = 0;
    const char* end = name.data() + name.size();
    const auto read = named ? std::from_chars(name.data() + dot + 1, end, channel) : std::from_chars_result{};
    if (!named || read.ec != std::errc() || read.ptr != end) {
      return InvalidArgument("mask line at update " + std::to_string(snapshot.update) + ": field \"" + name +
                             "\" is not <layer>.<channel>");
    }
    const std::string layer = name.substr(0, dot);
    if (snapshot.masks.empty() || snapshot.masks.back().layer != layer) {
      for (const MaskColumn& earlier : snapshot.masks) {
        if (earlier.layer == layer) {
          return InvalidArgument("mask line at update " + std::to_string(snapshot.update) + ": field \"" + name +
                                 "\": mask \"" + layer + "\" comes back after another");
        }
      }
      snapshot.masks.push_back({layer, {}});
    }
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
