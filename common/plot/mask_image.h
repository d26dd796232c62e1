// The CFS masks over training as images (issue 18): one panel per run and mask, channels (rows)
// by updates (columns), each cell the mask's m (white 0: closed, dark blue 1: open), from the
// runs' <run_dir>/cfs_masks.jsonl (common/metrics/mask_log.h owns its lines). Columns sit on
// the log's own grid (the smallest step between its lines, every learner.mask_every_updates);
// an update without a line (a crash's lost updates) is a blank column, and a resumed learner's
// second line for an update replaces the first. Beyond kMaxColumns columns every n-th is drawn.
// Pure functions but ReadMaskLog; thread-safe.
#pragma once

#include <string>
#include <vector>

#include "common/metrics/mask_log.h"
#include "common/plot/chart.h"
#include "common/util/status.h"

namespace cfsnav::plot {

// The lines of a mask log that read as mask lines, in file order; those that do not are counted
// in `*skipped`. NotFound without the file, InvalidArgument without a mask line.
Expected<std::vector<metrics::MaskSnapshot>> ReadMaskLog(const std::string& path, int* skipped = nullptr);

struct MaskRun {
  std::string name;  // the panels' titles
  std::vector<metrics::MaskSnapshot> snapshots;
};

inline constexpr std::size_t kMaxColumns = 1000;

Figure MaskImageFigure(const std::vector<MaskRun>& runs);

}  // namespace cfsnav::plot
