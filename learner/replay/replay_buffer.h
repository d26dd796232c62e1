// The learner's replay buffer. Transitions arrive per stream (one stream per actor UAV) in
// order; each depth frame is stored once, in the bytes it came in over the wire (8 bits: one
// byte a pixel, 16: two, little endian; decoded only when sampled), and a transition keeps the
// ids of the k + 1 frames its observation and next observation stack are made of (an episode's
// first frame repeated before it, as the actor stacks).
//
//   StartEpisode(stream, first frame, vector obs)
//   Add(stream, action, reward, terminal, truncated, next frame, next vector obs) -> one
//     transition; terminal or truncated ends the stream's episode
//   Sample(n, rng) -> a sac::Batch: stacks rebuilt from frame ids, dequantised to [0, 1]
//
// Capacity: `capacity` transitions, oldest evicted first; frames live in a ring of
// frame_capacity slots with a generation per slot, so a transition whose frames were
// overwritten is never returned (sampling draws again). Uniform sampling; seeded by the
// caller.
//
// Persistence (learner/replay/replay_store.h) reads the buffer through Mark() and the Copy*
// calls and refills an empty one through Restore*: frame ids and transition sequence numbers
// (seq: the insert count when it was added) are never reused, so what an id or a seq names never
// changes and a copy taken in pieces, the lock released between them, is consistent with the
// Mark taken before it.
//
// Thread-safe (one mutex): the ingest thread adds, the trainer samples, the persister copies;
// each Copy* call holds the lock for a bounded slice (kCopySlice items), never for the whole
// buffer. Restore* only before ingest starts.
#pragma once

#include <array>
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

// A stream's open episode: the ids of its last k frames and its latest vector observation.
struct OpenEpisode {
  uint64_t stream = 0;
  std::vector<uint64_t> history;
  std::array<float, obs::kVectorObsDim> vec{};
};

// The buffer's position at one instant: everything before next_frame_id / inserted has been
// stored; frames from oldest_frame_id and transitions from oldest_seq may still be held.
struct ReplayMark {
  uint64_t next_frame_id = 1;
  int64_t inserted = 0;
  uint64_t oldest_frame_id = 1;
  int64_t oldest_seq = 0;
  std::vector<OpenEpisode> open_episodes;
};

// Frames and transitions copied out of (or into) the buffer, column by column: frame i has id
// frame_ids[i] and bytes frames[i * frame_bytes ...]; transition j has seq first_seq + j, frame
// ids transition_frame_ids[j * (k + 1) ...], and kVectorObsDim / kActionDim values a piece.
struct ReplayChunk {
  std::vector<uint64_t> frame_ids;
  std::vector<uint8_t> frames;
  int64_t first_seq = 0;
  std::vector<uint64_t> transition_frame_ids;
  std::vector<float> vec, next_vec, action, reward;
  std::vector<uint8_t> terminal;

  int64_t transitions() const { return static_cast<int64_t>(reward.size()); }
};

class ReplayBuffer {
 public:
  // Items a Copy* call copies per lock hold: 256 frames of 64x64 are 1 MiB, a fraction of a ms.
  static constexpr int kCopySlice = 256;

  explicit ReplayBuffer(ReplayOptions options);

  // frame: one encoded frame as on the wire (obs::ObservationSpec::Encode); vec: kVectorObsDim values.
  Status StartEpisode(uint64_t stream, std::span<const uint8_t> frame, std::span<const float> vec);
  Status Add(uint64_t stream, std::span<const float> action, float reward, bool terminal, bool truncated,
             std::span<const uint8_t> next_frame, std::span<const float> next_vec);
  // Ends the open episodes of streams in [first_stream, end_stream) (their next steps are
  // orphans until an episode start): their actor's steps were lost between two batches.
  void EndEpisodes(uint64_t first_stream, uint64_t end_stream);

  // Fails with kFailedPrecondition when empty. `restored`, when given, receives how many of the
  // n came from a restored buffer (written before the learner restarted).
  Expected<sac::Batch> Sample(int n, std::mt19937_64* rng, int* restored = nullptr) const;

  int64_t size() const;
  int64_t inserted() const;  // transitions ever added, restored ones included
  // Whether `stream` has an episode open (its next Add is accepted without a StartEpisode).
  bool InEpisode(uint64_t stream) const;
  // Bytes the buffer holds at capacity (for the start-up memory and disk checks).
  static int64_t BytesAtCapacity(const ReplayOptions& options);
  const ReplayOptions& options() const { return options_; }
  std::size_t frame_bytes() const { return frame_bytes_; }

  // Persistence. Copy* append what is still held of frames with ids in [from, to) and of
  // transitions with seq in [from, to) (a transition only with its whole range from the first
  // held one on: chunk->first_seq is set by the first). They return the longest time, in ms, one
  // lock hold took.
  ReplayMark Mark() const;
  double CopyFrames(uint64_t from, uint64_t to, ReplayChunk* chunk) const;
  double CopyTransitions(int64_t from, int64_t to, ReplayChunk* chunk) const;
  // Refills an empty buffer: chunks in ascending order, then FinishRestore with the mark they were
  // written under. A transition whose seq does not follow the previous restored one starts the
  // buffer anew from it (what came before was lost). Restored transitions are tagged as such.
  Status RestoreChunk(const ReplayChunk& chunk);
  // Takes over the mark's counters and those of its open episodes whose frames were all restored;
  // returns how many episodes that is.
  int FinishRestore(const ReplayMark& mark);

 private:
  struct Transition {
    float vec[obs::kVectorObsDim], next_vec[obs::kVectorObsDim], action[obs::kActionDim];
    float reward;
    bool terminal;
    bool restored;
  };
  struct Stream {
    std::vector<uint64_t> history;  // the last k frame ids
    float vec[obs::kVectorObsDim];
    bool in_episode = false;
  };
  uint64_t StoreFrame(std::span<const uint8_t> frame) CFSNAV_REQUIRES(mu_);  // returns the global id
  void PutFrame(uint64_t id, std::span<const uint8_t> frame) CFSNAV_REQUIRES(mu_);
  bool FrameHeld(uint64_t id) const CFSNAV_REQUIRES(mu_);
  // The slot of seq's transition and where its frame ids start.
  std::size_t Slot(int64_t seq) const { return static_cast<std::size_t>(seq % options_.capacity); }
  const uint64_t* FrameIds(int64_t seq) const CFSNAV_REQUIRES(mu_);
  // Stores a transition as the next seq.
  Transition& Append(std::span<const uint64_t> frame_ids) CFSNAV_REQUIRES(mu_);
  bool Valid(int64_t seq) const CFSNAV_REQUIRES(mu_);
  void CopyStack(int64_t seq, int first, float* out) const CFSNAV_REQUIRES(mu_);

  ReplayOptions options_;
  std::size_t frame_bytes_;
  std::size_t ids_per_transition_;  // k + 1
  mutable Mutex mu_;
  std::vector<uint8_t> frames_ CFSNAV_GUARDED_BY(mu_);    // frame_capacity * frame_bytes
  std::vector<uint64_t> slot_id_ CFSNAV_GUARDED_BY(mu_);  // global id held by each slot
  uint64_t next_frame_id_ CFSNAV_GUARDED_BY(mu_) = 1;     // 0 marks an empty slot
  // Ring of capacity transitions: seq s in slot s % capacity; seqs [inserted_ - held_, inserted_).
  std::vector<Transition> transitions_ CFSNAV_GUARDED_BY(mu_);
  std::vector<uint64_t> transition_frames_ CFSNAV_GUARDED_BY(mu_);  // capacity * (k + 1)
  int64_t inserted_ CFSNAV_GUARDED_BY(mu_) = 0;
  int64_t held_ CFSNAV_GUARDED_BY(mu_) = 0;
  std::unordered_map<uint64_t, Stream> streams_ CFSNAV_GUARDED_BY(mu_);
};

}  // namespace cfsnav::learner::replay
