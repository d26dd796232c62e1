// The launcher's validation during training (config `eval`): every checkpoint on the grid of
// eval.every_updates (its update count a multiple of it) is validated, oldest first, by
//   cfsnav-eval --validate RUN_DIR --checkpoint <that file, pinned> <the shared args>
// run as a child at nice eval.niceness, one at a time, its output printed as "[eval] line".
// Each grid checkpoint is pinned (CheckpointStore::Pin) as soon as it is seen and stays pinned
// until its validation ends: a niced child on a busy machine falls behind the learner, whose
// keep-last rule would delete the checkpoint's own name, and validating whatever is newest when
// the child is free would put the curve off its grid (and skip the checkpoints a stability
// check must read). A grid checkpoint deleted before it was seen (keep_last 1 and a fast
// learner) is replaced by the oldest later one, with a line that says so. What was validated
// is read back from RUN_DIR/eval.jsonl (common/metrics/validation_log.h), and the pins a
// stopped launcher left are its queue, so a restarted launcher goes on where the last one was.
// cfsnav-eval owns the evaluation, the log and best.pb; this only decides what and when.
// Not thread-safe: the launcher's thread calls it (deploy/local_cluster.h).
#pragma once

#include <cstdint>
#include <deque>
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
  // Prints what the running validation wrote and reaps it; pins the grid checkpoints that
  // appeared; starts the oldest pinned one when none runs and `may_start`.
  void Poll(bool may_start);
  // The running validation, for the launcher's wait on output; nullptr when none runs.
  Subprocess* running() { return process_ ? &*process_ : nullptr; }
  // At the end of the run: with `validate_last`, validates every grid checkpoint still queued,
  // then the final checkpoint if it is newer than the last one validated (also when it is off
  // the grid: the budget's last checkpoint is what a stability check reads); without, stops the
  // running one (SIGTERM) and leaves the queue pinned for the next launcher. Returns when none
  // runs.
  void Finish(bool validate_last);

 private:
  struct Queued {
    int64_t updates = 0;
    std::string checkpoint;  // the ckpt- name it had, for the log
    std::string pinned;      // what the validation reads
  };

  // Pins and queues the checkpoints past the queue's end that are on the grid, or that stand in
  // for a grid checkpoint deleted unseen.
  void QueueNew();
  // Pins `checkpoint` and queues it; false when it was deleted first.
  bool Enqueue(const std::string& checkpoint, int64_t updates);
  void StartNext();
  void Drain();
  void WaitForRunning();
  int64_t QueueEnd() const { return queue_.empty() ? last_validated_ : queue_.back().updates; }

  ValidationOptions options_;
  int64_t last_validated_ = 0;  // update count of the last checkpoint validated or tried
  std::deque<Queued> queue_;    // pinned, oldest first, all past last_validated_
  std::optional<Subprocess> process_;
  Queued running_;            // the running validation's checkpoint
  bool keep_pinned_ = false;  // stopping: a killed validation's pin stays for the next launcher
};

}  // namespace cfsnav::deploy
