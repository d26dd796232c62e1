// The launcher's validation during training (config `eval`): when the run's newest checkpoint is
// eval.every_updates past the last one validated, it runs
//   cfsnav-eval --validate RUN_DIR --checkpoint <that file, pinned> <the shared args>
// as a child at nice eval.niceness, one at a time, its output printed as "[eval] line". The
// file is pinned (CheckpointStore::Pin) until the child ends: a niced child on a busy machine
// may start after the learner's keep-last rule deleted the checkpoint's own name. What
// was validated is read back from RUN_DIR/eval.jsonl (common/metrics/validation_log.h), so a
// restarted launcher goes on where the last one was. cfsnav-eval owns the evaluation, the log
// and best.pb; this only decides when.
// Not thread-safe: the launcher's thread calls it (deploy/local_cluster.h).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/util/status.h"
#include "common/util/subprocess.h"

namespace cfsnav::deploy {

struct ValidationOptions {
  int64_t every_updates = 0;  // 0: off
  int niceness = 19;
  std::string eval_binary;               // cfsnav-eval
  std::vector<std::string> shared_args;  // --config, --set, --log-level
  std::string run_dir;
};

class ValidationRunner {
 public:
  explicit ValidationRunner(ValidationOptions options);

  bool enabled() const { return options_.every_updates > 0; }
  // Before the run: the eval section's scenarios checked (cfsnav-eval --validate --dry-run);
  // kInvalidArgument with its message when they are refused.
  Status Check() const;
  // Prints what the running validation wrote and reaps it; starts one when a checkpoint is due
  // and `may_start`.
  void Poll(bool may_start);
  // The running validation, for the launcher's wait on output; nullptr when none runs.
  Subprocess* running() { return process_ ? &*process_ : nullptr; }
  // At the end of the run: with `validate_last`, lets the running validation finish and then
  // validates the final checkpoint if it is newer than the last one validated (also when it is
  // less than every_updates past it, as after a resume off the schedule: the budget's last
  // checkpoint is what a stability check reads); without, stops the running one (SIGTERM).
  // Returns when none runs.
  void Finish(bool validate_last);

 private:
  // The newest checkpoint when it is due for validation: every_updates past the last one
  // validated, or (once the run has ended) any newer.
  std::optional<std::string> Due(bool run_ended) const;
  void Start(const std::string& checkpoint, int64_t updates);
  void Drain();

  ValidationOptions options_;
  int64_t last_validated_ = 0;  // update count of the last checkpoint validated or tried
  std::optional<Subprocess> process_;
  std::string pinned_;  // the running validation's checkpoint
};

}  // namespace cfsnav::deploy
