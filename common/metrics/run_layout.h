// A run directory's shared files (the learner's learner.run_dir, cfsnav-launch's --run-dir): the
// one place their names are spelled. Every writer and reader calls these paths;
// tests/layout/check_layout.py refuses the names spelled as a path anywhere else.
//
//   <run_dir>/metrics.jsonl     the learner's metrics lines (metrics_record.h, metrics_log.h)
//   <run_dir>/eval.jsonl        the validations of its checkpoints (validation_log.h)
//   <run_dir>/cfs_masks.jsonl   with CFS, the masks over training (mask_log.h)
//   <run_dir>/config.pbtxt      the resolved config the learner last started with
//
// The run directory's folders have their own owners: checkpoints/ is
// common/checkpoint/checkpoint_store.h's, replay/ learner/replay/replay_store.h's.
// Pure functions; thread-safe.
#pragma once

#include <string>

namespace cfsnav::metrics {

std::string MetricsLogPath(const std::string& run_dir);
std::string ValidationLogPath(const std::string& run_dir);
std::string MaskLogPath(const std::string& run_dir);
std::string RunConfigPath(const std::string& run_dir);

}  // namespace cfsnav::metrics
