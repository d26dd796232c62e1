// The learner's ingest: transition batches from DDS, checked (common/dds/wire.h), admitted by
// the rate limiter, then into replay. Refused batches are counted by reason and dropped;
// nothing that arrives can crash or stall the learner.
//
//   Subscriber<TransitionBatchMsg> --take one--> CheckTransitions --accepted only--> seq gap accounting
//     --> RateLimiter::AwaitAndInsert(steps) (while held back, no more batches are taken: the
//         reader's resource limits fill and the actors' reliable writes block = backpressure)
//     --> ReplayBuffer::StartEpisode / Add per UAV step (stream = actor_id << 16 | uav)
//
// An actor whose accepted batches come with a gap (steps lost on the way, refused, or sent while
// this learner was down) has its open episodes ended in replay: their frame stacks would join steps that are not
// consecutive; its next steps are orphans until an episode start.
//
// PollOnce() is called by the ingest thread only; counters() and LastSeqs() are thread-safe;
// ResumeSeqs() before the ingest thread starts.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <vector>

#include "common/dds/topics.h"
#include "common/dds/wire.h"
#include "common/util/mutex.h"
#include "learner/replay/rate_limiter.h"
#include "learner/replay/replay_buffer.h"

namespace cfsnav::learner::ingest {

struct IngestCounters {
  uint64_t batches = 0, steps = 0;                       // accepted
  std::array<uint64_t, dds::kRejectionKinds> refused{};  // batches, by dds::Rejection
  uint64_t seq_gaps = 0;                                 // batches missing between an actor's consecutive seq numbers
  uint64_t actor_restarts = 0;                           // an actor's seq went back (it restarted)
  uint64_t orphan_steps = 0;                             // steps of an episode whose start this learner never saw
  std::map<uint32_t, uint64_t> steps_by_actor;           // accepted, per actor id
};

class Ingest {
 public:
  Ingest(dds::Subscriber<dds::TransitionBatchMsg>* input, replay::ReplayBuffer* replay, replay::RateLimiter* limiter,
         dds::BatchExpectation expect);

  // Takes at most one batch (waiting up to `timeout` for it) and ingests it. kCancelled once
  // `stop` is set while held back by the rate limiter, or the limiter is closed.
  Status PollOnce(std::chrono::milliseconds timeout, const std::atomic<bool>& stop);

  IngestCounters counters() const;
  // The last batch seq taken per actor (persisted with replay), and taking them over on resume.
  std::map<uint32_t, uint64_t> LastSeqs() const;
  void ResumeSeqs(std::map<uint32_t, uint64_t> last_seq);

 private:
  Status Admit(const dds::TransitionBatchMsg& batch, const std::atomic<bool>& stop);

  dds::Subscriber<dds::TransitionBatchMsg>* input_;
  replay::ReplayBuffer* replay_;
  replay::RateLimiter* limiter_;
  dds::BatchExpectation expect_;
  mutable Mutex mu_;
  std::map<uint32_t, uint64_t> last_seq_ CFSNAV_GUARDED_BY(mu_);  // per actor
  IngestCounters counters_ CFSNAV_GUARDED_BY(mu_);
};

}  // namespace cfsnav::learner::ingest
