// The learner's replay buffer. Transitions arrive per stream (one stream per actor UAV) in
// order; each depth frame is stored once, in the bytes it came in over the wire (8 bits: one
// byte a pixel, 16: two, little endian; decoded only when sampled), and a transition keeps the ids of the k + 1 frames
// its observation and next observation stack are made of (an episode's first frame repeated before it, as the actor
// stacks).
//
//   StartEpisode(stream, first frame, vector obs)
//   Add(stream, action, reward, terminal, truncated, next frame, next vector obs) -> one
//     transition; terminal or truncated ends the stream's episode
//   Sample(n, rng) -> a sac::Batch: stacks rebuilt from frame ids, dequantised to [0, 1]
//
// Capacity: `capacity` transitions, oldest evicted first; frames live in a ring of
// frame_capacity slots with a generation per slot, so a transition whose frames were
// overwritten is never returned (sampling draws again). Uniform sampling; seeded by the
// caller. Thread-safe (one mutex): the ingest thread adds, the trainer samples.
#pragma once

#include <cstdint>
#include <random>
#include <span>
#include <unordered_map>
#include <vector>

#include "common/obs/observation_spec.h"
#include "common/util/mutex.h"
#include "common/util/status.h"
#include "learner/sac/batch.h"

namespace cfsnav::learner::replay {

struct ReplayOptions {
  int64_t capacity = 100000;         // transitions
  int64_t frame_capacity = 0;        // frames; 0: capacity * 5 / 4 + 1024
  obs::ObservationSpec observation;  // stack depth, frame shape and encoding
};

class ReplayBuffer {
 public:
  explicit ReplayBuffer(ReplayOptions options);

  // frame: one encoded frame as on the wire (obs::ObservationSpec::Encode); vec: kVectorObsDim values.
  Status StartEpisode(uint64_t stream, std::span<const uint8_t> frame, std::span<const float> vec);
  Status Add(uint64_t stream, std::span<const float> action, float reward, bool terminal, bool truncated,
             std::span<const uint8_t> next_frame, std::span<const float> next_vec);

  // Fails with kFailedPrecondition when empty.
  Expected<sac::Batch> Sample(int n, std::mt19937_64* rng) const;

  int64_t size() const;
  int64_t inserted() const;  // transitions ever added
  // Whether `stream` has an episode open (its next Add is accepted without a StartEpisode).
  bool InEpisode(uint64_t stream) const;
  // Bytes the buffer holds at capacity (for the start-up memory check).
  static int64_t BytesAtCapacity(const ReplayOptions& options);

 private:
  struct Transition {
    std::vector<uint64_t> frame_ids;  // k + 1 global frame ids
    float vec[obs::kVectorObsDim], next_vec[obs::kVectorObsDim], action[obs::kActionDim];
    float reward;
    bool terminal;
  };
  struct Stream {
    std::vector<uint64_t> history;  // the last k frame ids
    float vec[obs::kVectorObsDim];
    bool in_episode = false;
  };
  uint64_t StoreFrame(std::span<const uint8_t> frame) CFSNAV_REQUIRES(mu_);  // returns the global id
  bool Valid(const Transition& t) const CFSNAV_REQUIRES(mu_);
  void CopyStack(const Transition& t, int first, float* out) const CFSNAV_REQUIRES(mu_);

  ReplayOptions options_;
  std::size_t frame_bytes_;
  mutable Mutex mu_;
  std::vector<uint8_t> frames_ CFSNAV_GUARDED_BY(mu_);          // frame_capacity * frame_bytes
  std::vector<uint64_t> slot_id_ CFSNAV_GUARDED_BY(mu_);        // global id held by each slot
  uint64_t next_frame_id_ CFSNAV_GUARDED_BY(mu_) = 1;           // 0 marks an empty slot
  std::vector<Transition> transitions_ CFSNAV_GUARDED_BY(mu_);  // ring of capacity
  int64_t inserted_ CFSNAV_GUARDED_BY(mu_) = 0;
  std::unordered_map<uint64_t, Stream> streams_ CFSNAV_GUARDED_BY(mu_);
};

}  // namespace cfsnav::learner::replay
