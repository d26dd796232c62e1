// The replay buffer on disk: <run_dir>/replay/, beside the checkpoints, so that a learner killed
// at any instant (kill -9 included) restarts with the experience it had.
//
//   Persist(buffer, run state): what the buffer gained since the previous Persist (or since the
//     Restore) goes out as new segment files of at most segment_transitions transitions each;
//     then one manifest names every segment still needed and carries the open episodes, the
//     rate limiter's counters and the run totals. The manifest's write is the commit (the run
//     directory's rule, common/util/atomic_file.h): a crash before it leaves the previous
//     manifest, whose segments are all still there. Work per Persist grows with what changed.
//   Segments whose frames and transitions the buffer has all overwritten leave the manifest; a
//     segment file is deleted once no kept manifest (the newest keep_manifests) names it. As the
//     buffer wraps around, the files therefore hold what the buffer holds, compressed, plus the
//     segments the older kept manifests still name. A disk budget (> 0) is kept by dropping the
//     oldest segments from the newest manifest and keeping only that manifest: a restore then
//     holds the newest transitions that fit.
//   Restore(buffer): the newest manifest that reads; each of its segments that reads goes back
//     into the (empty) buffer; a missing or corrupt one is named in one line and the buffer
//     resumes from the segments after it (what is contiguous); corrupt manifests are skipped.
//
// The buffer is read through ReplayBuffer's Mark / Copy* (short lock holds), so ingest and
// training go on while a Persist runs. Thread-compatible: one persister at a time.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "common/util/status.h"
#include "learner/replay/replay_buffer.h"
#include "replay.pb.h"

namespace cfsnav::learner::replay {

struct ReplayStoreOptions {
  std::string run_dir;
  int keep_manifests = 3;
  int64_t disk_budget_bytes = 0;       // 0: none
  int64_t segment_transitions = 4096;  // at most, per segment file
};

// What the learner persists beside the buffer.
struct RunState {
  int64_t updates = 0;
  int64_t env_steps = 0, episodes = 0;
  double wall_time_s = 0;
  int64_t limiter_inserts = 0, limiter_samples = 0;
  std::map<uint32_t, uint64_t> last_seq;  // per actor: the last batch taken
};

struct RestoreReport {
  std::string manifest;          // the file restored from
  int64_t manifest_updates = 0;  // the learner's update count when it was written
  int64_t transitions = 0, frames = 0;
  int open_episodes = 0;
  std::vector<std::string> problems;  // one line per skipped manifest or segment
  RunState state;
};

struct PersistReport {
  int segments_written = 0;
  int64_t bytes_written = 0;
  int64_t disk_bytes = 0;           // every file the kept manifests name, and the manifests
  int64_t transitions_on_disk = 0;  // in the newest manifest's segments
  int segments_dropped = 0;         // overwritten, or over the budget
  bool over_budget = false;
  double longest_lock_ms = 0;  // the longest single hold of the buffer's lock
  double seconds = 0;
};

class ReplayStore {
 public:
  explicit ReplayStore(ReplayStoreOptions options);

  // kNotFound when no manifest reads (the line names each that did not); kFailedPrecondition
  // when the newest was written for another frame shape (nothing is restored then).
  Expected<RestoreReport> Restore(ReplayBuffer* buffer);
  // kResourceExhausted on a full disk (the manifest before stays the newest and whole; the
  // segments already written are named by the next manifest that commits).
  Expected<PersistReport> Persist(const ReplayBuffer& buffer, const RunState& state);

  const std::string& directory() const { return dir_; }
  // Memory a Persist or Restore holds at once beyond the buffer (one segment's columns, its
  // message and its compressed file), for the start-up memory check.
  static int64_t WorkingBytes(const ReplayOptions& buffer, int64_t segment_transitions);
  // Bytes the files take now.
  int64_t DiskBytes() const;
  // Manifest files present, oldest first.
  std::vector<std::string> Manifests() const;

 private:
  Status WriteSegment(const ReplayBuffer& buffer, const ReplayMark& mark, PersistReport* report);
  // Deletes manifests beyond the newest `keep` and the segment files none of those name.
  void CollectGarbage(int keep, PersistReport* report);

  ReplayStoreOptions options_;
  std::string dir_;
  uint64_t next_segment_id_ = 1, next_generation_ = 1;
  uint64_t persisted_frames_end_ = 1;                 // frames with smaller ids are in segments_
  int64_t persisted_seq_end_ = 0;                     // transitions too
  std::vector<cfsnav::replay::SegmentRef> segments_;  // what the next manifest names, oldest first
  bool warned_budget_ = false;
};

// Reads every manifest in `run_dir`/replay and every segment the newest names, checking each
// file whole and each segment's columns (the chaos soak's invariant): kDataLoss naming the first
// that does not read.
// Segments the newest manifest names but that a later commit deleted while this ran are no loss.
Status VerifyReplayDirectory(const std::string& run_dir);

}  // namespace cfsnav::learner::replay
