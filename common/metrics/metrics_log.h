// The learner's metrics log, <run_dir>/metrics.jsonl, as a file: one MetricsRecord line per
// Append, written whole or not at all. A line the disk refused part-way (ENOSPC, EFBIG) is cut
// off again, and Open() cuts a torn last line that a crash left (kill -9 between two writes), so
// that every line in the file parses and lines appended later never join a fragment.
// Thread-compatible: one writer.
#pragma once

#include <string>
#include <vector>

#include "common/metrics/metrics_record.h"
#include "common/util/status.h"

namespace cfsnav::metrics {

class MetricsLog {
 public:
  // Opens `path` for appending, creating it; a torn last line is removed (logged once).
  static Expected<MetricsLog> Open(const std::string& path);
  MetricsLog(MetricsLog&& other) noexcept;
  MetricsLog& operator=(MetricsLog&& other) noexcept;
  ~MetricsLog();

  // kResourceExhausted when the disk refused it: the file is as before the call.
  Status Append(const MetricsRecord& record);

 private:
  MetricsLog(int fd, std::string path) : fd_(fd), path_(std::move(path)) {}
  int fd_ = -1;
  std::string path_;
};

// The lines of a metrics log that parse and carry a finite "update"; those that do not (a line
// cut by a crash) are counted in `*skipped`. NotFound without the file, InvalidArgument without
// a line with "update".
Expected<std::vector<MetricsRecord>> ReadMetricsLog(const std::string& path, int* skipped = nullptr);

}  // namespace cfsnav::metrics
