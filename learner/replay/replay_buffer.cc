#include "learner/replay/replay_buffer.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace cfsnav::learner::replay {
namespace {

int64_t FrameCapacity(const ReplayOptions& o) {
  return o.frame_capacity > 0 ? o.frame_capacity : o.capacity * 5 / 4 + 1024;
}

double MillisecondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

ReplayBuffer::ReplayBuffer(ReplayOptions o)
    : options_(o),
      frame_bytes_(o.observation.FrameBytes()),
      ids_per_transition_(static_cast<std::size_t>(o.observation.frames + 1)),
      frames_(static_cast<std::size_t>(FrameCapacity(o)) * frame_bytes_, 0),
      slot_id_(static_cast<std::size_t>(FrameCapacity(o)), 0),
      transitions_(static_cast<std::size_t>(o.capacity)),
      transition_frames_(static_cast<std::size_t>(o.capacity) * ids_per_transition_, 0) {}

int64_t ReplayBuffer::BytesAtCapacity(const ReplayOptions& o) {
  return FrameCapacity(o) * static_cast<int64_t>(o.observation.FrameBytes() + sizeof(uint64_t)) +
         o.capacity * static_cast<int64_t>(sizeof(Transition) + (o.observation.frames + 1) * sizeof(uint64_t));
}

void ReplayBuffer::PutFrame(uint64_t id, std::span<const uint8_t> frame) {
  const std::size_t slot = static_cast<std::size_t>(id % slot_id_.size());
  std::copy(frame.begin(), frame.end(), frames_.begin() + static_cast<std::ptrdiff_t>(slot * frame_bytes_));
  slot_id_[slot] = id;
}

uint64_t ReplayBuffer::StoreFrame(std::span<const uint8_t> frame) {
  const uint64_t id = next_frame_id_++;
  PutFrame(id, frame);
  return id;
}

bool ReplayBuffer::FrameHeld(uint64_t id) const {
  return slot_id_[static_cast<std::size_t>(id % slot_id_.size())] == id;
}

const uint64_t* ReplayBuffer::FrameIds(int64_t seq) const {
  return transition_frames_.data() + Slot(seq) * ids_per_transition_;
}

ReplayBuffer::Transition& ReplayBuffer::Append(std::span<const uint64_t> frame_ids) {
  const int64_t seq = inserted_++;
  held_ = std::min(held_ + 1, options_.capacity);
  std::copy(frame_ids.begin(), frame_ids.end(), transition_frames_.begin() + Slot(seq) * ids_per_transition_);
  return transitions_[Slot(seq)];
}

Status ReplayBuffer::StartEpisode(uint64_t stream, std::span<const uint8_t> frame, std::span<const float> vec) {
  if (frame.size() != frame_bytes_ || vec.size() != obs::kVectorObsDim) {
    return InvalidArgument("replay: episode start of stream " + std::to_string(stream) + " has " +
                           std::to_string(frame.size()) + " frame bytes and " + std::to_string(vec.size()) +
                           " vector values (need " + std::to_string(frame_bytes_) + " and " +
                           std::to_string(obs::kVectorObsDim) + ")");
  }
  MutexLock lock(&mu_);
  Stream& s = streams_[stream];
  s.history.assign(options_.observation.frames, StoreFrame(frame));
  std::copy(vec.begin(), vec.end(), s.vec);
  s.in_episode = true;
  return Status::Ok();
}

bool ReplayBuffer::InEpisode(uint64_t stream) const {
  MutexLock lock(&mu_);
  const auto it = streams_.find(stream);
  return it != streams_.end() && it->second.in_episode;
}

void ReplayBuffer::EndEpisodes(uint64_t first_stream, uint64_t end_stream) {
  MutexLock lock(&mu_);
  for (auto& [id, s] : streams_) {
    if (id >= first_stream && id < end_stream) s.in_episode = false;
  }
}

Status ReplayBuffer::Add(uint64_t stream, std::span<const float> action, float reward, bool terminal, bool truncated,
                         std::span<const uint8_t> next_frame, std::span<const float> next_vec) {
  if (next_frame.size() != frame_bytes_ || next_vec.size() != obs::kVectorObsDim || action.size() != obs::kActionDim) {
    return InvalidArgument("replay: transition of stream " + std::to_string(stream) + " has the wrong shape");
  }
  MutexLock lock(&mu_);
  auto it = streams_.find(stream);
  if (it == streams_.end() || !it->second.in_episode) {
    return FailedPrecondition("replay: transition for stream " + std::to_string(stream) + " outside an episode");
  }
  Stream& s = it->second;
  const uint64_t new_frame = StoreFrame(next_frame);
  s.history.push_back(new_frame);
  Transition& t = Append(s.history);
  std::copy(std::begin(s.vec), std::end(s.vec), t.vec);
  std::copy(next_vec.begin(), next_vec.end(), t.next_vec);
  std::copy(action.begin(), action.end(), t.action);
  t.reward = reward;
  t.terminal = terminal;
  t.restored = false;
  s.history.erase(s.history.begin());
  std::copy(next_vec.begin(), next_vec.end(), s.vec);
  if (terminal || truncated) s.in_episode = false;
  return Status::Ok();
}

bool ReplayBuffer::Valid(int64_t seq) const {
  const uint64_t* ids = FrameIds(seq);
  for (std::size_t f = 0; f < ids_per_transition_; ++f) {
    if (!FrameHeld(ids[f])) return false;
  }
  return true;
}

void ReplayBuffer::CopyStack(int64_t seq, int first, float* out) const {
  const obs::ObservationSpec& o = options_.observation;
  const uint64_t* ids = FrameIds(seq);
  for (int f = 0; f < o.frames; ++f) {
    const std::size_t slot = static_cast<std::size_t>(ids[first + f] % slot_id_.size());
    o.Decode(std::span<const uint8_t>(frames_).subspan(slot * frame_bytes_, frame_bytes_),
             std::span<float>(out + f * o.Pixels(), o.Pixels()));
  }
}

Expected<sac::Batch> ReplayBuffer::Sample(int n, std::mt19937_64* rng, int* restored) const {
  MutexLock lock(&mu_);
  if (held_ == 0) return FailedPrecondition("replay: sampling an empty buffer");
  sac::Batch b;
  const auto stacked = static_cast<Eigen::Index>(options_.observation.StackValues());
  b.frames.resize(n, stacked);
  b.next_frames.resize(n, stacked);
  b.vec.resize(n, obs::kVectorObsDim);
  b.next_vec.resize(n, obs::kVectorObsDim);
  b.action.resize(n, obs::kActionDim);
  b.reward.resize(n, 1);
  b.not_done.resize(n, 1);
  if (restored != nullptr) *restored = 0;
  std::uniform_int_distribution<int64_t> pick(inserted_ - held_, inserted_ - 1);
  for (int i = 0; i < n; ++i) {
    int64_t seq = -1;
    for (int attempt = 0; attempt < 64 && seq < 0; ++attempt) {
      const int64_t candidate = pick(*rng);
      if (Valid(candidate)) seq = candidate;
    }
    if (seq < 0) return Internal("replay: no transition with intact frames in 64 draws (frame_capacity too small)");
    const Transition& t = transitions_[Slot(seq)];
    CopyStack(seq, 0, b.frames.row(i).data());
    CopyStack(seq, 1, b.next_frames.row(i).data());
    for (int d = 0; d < obs::kVectorObsDim; ++d) {
      b.vec(i, d) = t.vec[d];
      b.next_vec(i, d) = t.next_vec[d];
    }
    for (int d = 0; d < obs::kActionDim; ++d) b.action(i, d) = t.action[d];
    b.reward(i, 0) = t.reward;
    b.not_done(i, 0) = t.terminal ? 0.0f : 1.0f;
    if (restored != nullptr && t.restored) ++*restored;
  }
  return b;
}

int64_t ReplayBuffer::size() const {
  MutexLock lock(&mu_);
  return held_;
}

int64_t ReplayBuffer::inserted() const {
  MutexLock lock(&mu_);
  return inserted_;
}

ReplayMark ReplayBuffer::Mark() const {
  MutexLock lock(&mu_);
  ReplayMark m;
  m.next_frame_id = next_frame_id_;
  m.inserted = inserted_;
  const auto frame_capacity = static_cast<uint64_t>(slot_id_.size());
  m.oldest_frame_id = next_frame_id_ > frame_capacity ? next_frame_id_ - frame_capacity : 1;
  m.oldest_seq = inserted_ - held_;
  for (const auto& [id, s] : streams_) {
    if (!s.in_episode) continue;
    OpenEpisode& e = m.open_episodes.emplace_back();
    e.stream = id;
    e.history = s.history;
    std::copy(std::begin(s.vec), std::end(s.vec), e.vec.begin());
  }
  std::sort(m.open_episodes.begin(), m.open_episodes.end(),
            [](const OpenEpisode& a, const OpenEpisode& b) { return a.stream < b.stream; });
  return m;
}

double ReplayBuffer::CopyFrames(uint64_t from, uint64_t to, ReplayChunk* chunk) const {
  double longest_ms = 0;
  for (uint64_t begin = from; begin < to; begin += kCopySlice) {
    const uint64_t end = std::min<uint64_t>(to, begin + kCopySlice);
    MutexLock lock(&mu_);
    const auto held_at = std::chrono::steady_clock::now();
    for (uint64_t id = begin; id < end; ++id) {
      if (!FrameHeld(id)) continue;
      const std::size_t slot = static_cast<std::size_t>(id % slot_id_.size());
      chunk->frame_ids.push_back(id);
      chunk->frames.insert(chunk->frames.end(), frames_.begin() + static_cast<std::ptrdiff_t>(slot * frame_bytes_),
                           frames_.begin() + static_cast<std::ptrdiff_t>((slot + 1) * frame_bytes_));
    }
    longest_ms = std::max(longest_ms, MillisecondsSince(held_at));
  }
  return longest_ms;
}

double ReplayBuffer::CopyTransitions(int64_t from, int64_t to, ReplayChunk* chunk) const {
  double longest_ms = 0;
  for (int64_t begin = from; begin < to; begin += kCopySlice) {
    const int64_t end = std::min<int64_t>(to, begin + kCopySlice);
    MutexLock lock(&mu_);
    const auto held_at = std::chrono::steady_clock::now();
    // Only held seqs, and only a contiguous run: an evicted one in the middle means the ring
    // wrapped past it while the lock was released, so whatever came before it is gone too.
    for (int64_t seq = std::max(begin, inserted_ - held_); seq < std::min(end, inserted_); ++seq) {
      if (chunk->transitions() == 0) {
        chunk->first_seq = seq;
      } else if (chunk->first_seq + chunk->transitions() != seq) {
        chunk->transition_frame_ids.clear();
        chunk->vec.clear();
        chunk->next_vec.clear();
        chunk->action.clear();
        chunk->reward.clear();
        chunk->terminal.clear();
        chunk->first_seq = seq;
      }
      const Transition& t = transitions_[Slot(seq)];
      const uint64_t* ids = FrameIds(seq);
      chunk->transition_frame_ids.insert(chunk->transition_frame_ids.end(), ids, ids + ids_per_transition_);
      chunk->vec.insert(chunk->vec.end(), std::begin(t.vec), std::end(t.vec));
      chunk->next_vec.insert(chunk->next_vec.end(), std::begin(t.next_vec), std::end(t.next_vec));
      chunk->action.insert(chunk->action.end(), std::begin(t.action), std::end(t.action));
      chunk->reward.push_back(t.reward);
      chunk->terminal.push_back(t.terminal ? 1 : 0);
    }
    longest_ms = std::max(longest_ms, MillisecondsSince(held_at));
  }
  return longest_ms;
}

Status ReplayBuffer::RestoreChunk(const ReplayChunk& c) {
  const std::size_t n = static_cast<std::size_t>(c.transitions());
  if (c.frames.size() != c.frame_ids.size() * frame_bytes_ ||
      c.transition_frame_ids.size() != n * ids_per_transition_ || c.vec.size() != n * obs::kVectorObsDim ||
      c.next_vec.size() != n * obs::kVectorObsDim || c.action.size() != n * obs::kActionDim || c.terminal.size() != n) {
    return InvalidArgument("replay: a restored chunk's columns do not match its counts");
  }
  MutexLock lock(&mu_);
  for (std::size_t i = 0; i < c.frame_ids.size(); ++i) {
    if (c.frame_ids[i] == 0) return InvalidArgument("replay: a restored chunk has frame id 0");
    PutFrame(c.frame_ids[i], std::span(c.frames).subspan(i * frame_bytes_, frame_bytes_));
    next_frame_id_ = std::max(next_frame_id_, c.frame_ids[i] + 1);
  }
  if (n > 0 && c.first_seq != inserted_) {
    inserted_ = c.first_seq;  // a gap: what was before it cannot be sampled as one buffer
    held_ = 0;
  }
  for (std::size_t j = 0; j < n; ++j) {
    Transition& t = Append(std::span(c.transition_frame_ids).subspan(j * ids_per_transition_, ids_per_transition_));
    std::copy_n(c.vec.begin() + j * obs::kVectorObsDim, obs::kVectorObsDim, t.vec);
    std::copy_n(c.next_vec.begin() + j * obs::kVectorObsDim, obs::kVectorObsDim, t.next_vec);
    std::copy_n(c.action.begin() + j * obs::kActionDim, obs::kActionDim, t.action);
    t.reward = c.reward[j];
    t.terminal = c.terminal[j] != 0;
    t.restored = true;
  }
  return Status::Ok();
}

int ReplayBuffer::FinishRestore(const ReplayMark& mark) {
  MutexLock lock(&mu_);
  next_frame_id_ = std::max(next_frame_id_, mark.next_frame_id);
  int open = 0;
  for (const OpenEpisode& e : mark.open_episodes) {
    if (e.history.size() != static_cast<std::size_t>(options_.observation.frames)) continue;
    bool whole = true;
    for (uint64_t id : e.history) whole = whole && FrameHeld(id);
    if (!whole) continue;
    Stream& s = streams_[e.stream];
    s.history = e.history;
    std::copy(e.vec.begin(), e.vec.end(), s.vec);
    s.in_episode = true;
    ++open;
  }
  return open;
}

}  // namespace cfsnav::learner::replay
