// <run_dir>/eval.jsonl, the validation log: one line per evaluation of a checkpoint during
// training (cfsnav-eval --validate, started by cfsnav-launch every eval.every_updates), the
// owner of that format. Each line is a MetricsRecord (common/metrics/metrics_record.h):
//
//   {"update":2000,"success_rate":0.9,"spl":0.81,"extra_distance":0.42,"speed":1.1,
//    "uav_episodes":40,"seconds":31.5,"best_update":2000,"best_success_rate":0.9}
//
// success_rate, spl (fractions), extra_distance (m, over the arrived; null when none arrived)
// and speed (m/s) are over
// all UAV-episodes of the validation scenarios; best_* name the checkpoint kept as `best` after
// this evaluation. Written by one evaluation at a time (the launcher runs no two at once);
// read by the launcher (what is already done), the learner (its dashboard and /metrics) and
// cfsnav-study (curves, the chosen checkpoint). Thread-compatible.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/metrics/metrics_record.h"
#include "common/util/status.h"

namespace cfsnav::metrics {

struct ValidationResult {
  int64_t update = 0;  // the evaluated checkpoint's
  double success_rate = 0, spl = 0, extra_distance = 0, speed = 0;
  int64_t uav_episodes = 0;
  double seconds = 0;  // the evaluation's wall time
  int64_t best_update = 0;
  double best_success_rate = 0;

  MetricsRecord ToRecord() const;
  // kInvalidArgument naming the first field that is missing.
  static Expected<ValidationResult> FromRecord(const MetricsRecord& record);
};

// One line as AppendValidation writes it; the error names what is wrong.
Expected<ValidationResult> ParseValidationLine(std::string_view line);
// Every line of `path` that parses, in order (an empty list when the file does not exist;
// lines that do not parse, a torn tail, are passed over).
std::vector<ValidationResult> ReadValidationLog(const std::string& path);
// Appends one line, whole or not at all (MetricsLog).
Status AppendValidation(const std::string& path, const ValidationResult& result);

// The newest line of a validation log, read again only when the file's size changed (the
// learner asks at every metrics line). Thread-compatible.
class ValidationLogWatch {
 public:
  explicit ValidationLogWatch(std::string path) : path_(std::move(path)) {}
  std::optional<ValidationResult> Latest();

 private:
  std::string path_;
  std::uintmax_t size_ = 0;
  std::optional<ValidationResult> latest_;
};

// Whether `candidate` should replace `best` as the kept checkpoint: higher success, or the same
// success with a higher SPL (ties keep the earlier one).
bool BetterValidation(const ValidationResult& candidate, const ValidationResult& best);

}  // namespace cfsnav::metrics
