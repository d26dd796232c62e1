// The CFS masks' log, <run_dir>/cfs_masks.jsonl: the owner of its lines. Every
// learner.mask_every_updates the learner appends one MetricsRecord line (written whole by
// common/metrics/metrics_log.h) with each mask's value per channel, named <layer>.<channel>:
//
//   {"update":1200,"latent.0":1,"latent.1":0,...,"hidden1.0":0.5,...}
//
// cfsnav-plot reads it back into MaskSnapshots for the mask image (common/plot/mask_image.h);
// the dashboard's /api/masks serves the learner's recent lines (learner/telemetry.h). Value
// types and pure functions; thread-safe.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/metrics/metrics_record.h"
#include "common/metrics/run_layout.h"  // MaskLogPath: where the log lives
#include "common/util/status.h"

namespace cfsnav::metrics {

struct MaskColumn {
  std::string layer;          // the mask's name (policy::CfsMaskStats::name)
  std::vector<double> value;  // m per channel, channel 0 first
};

struct MaskSnapshot {
  int64_t update = 0;
  std::vector<MaskColumn> masks;  // in the order the line holds them
};

MetricsRecord MaskRecord(const MaskSnapshot& snapshot);
// A line read back; InvalidArgument naming the field when it is not a mask line (no update, a
// name without ".<channel>", channels out of order).
Expected<MaskSnapshot> MaskSnapshotOf(const MetricsRecord& record);

}  // namespace cfsnav::metrics
