#include "learner/replay/replay_buffer.h"

#include <algorithm>
#include <cmath>

namespace cfsnav::learner::replay {
namespace {

int64_t FrameCapacity(const ReplayOptions& o) {
  return o.frame_capacity > 0 ? o.frame_capacity : o.capacity * 5 / 4 + 1024;
}

}  // namespace

ReplayBuffer::ReplayBuffer(ReplayOptions o)
    : options_(o),
      frame_bytes_(o.observation.FrameBytes()),
      frames_(static_cast<std::size_t>(FrameCapacity(o)) * frame_bytes_, 0),
      slot_id_(static_cast<std::size_t>(FrameCapacity(o)), 0) {
  transitions_.reserve(static_cast<std::size_t>(o.capacity));
}

int64_t ReplayBuffer::BytesAtCapacity(const ReplayOptions& o) {
  return FrameCapacity(o) * static_cast<int64_t>(o.observation.FrameBytes()) +
         o.capacity * static_cast<int64_t>(sizeof(Transition) + (o.observation.frames + 1) * sizeof(uint64_t));
}

uint64_t ReplayBuffer::StoreFrame(std::span<const uint8_t> frame) {
  const uint64_t id = next_frame_id_++;
  const std::size_t slot = static_cast<std::size_t>(id % slot_id_.size());
  std::copy(frame.begin(), frame.end(), frames_.begin() + static_cast<std::ptrdiff_t>(slot * frame_bytes_));
  slot_id_[slot] = id;
  return id;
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
  Transition t;
  t.frame_ids = s.history;
  t.frame_ids.push_back(new_frame);
  std::copy(std::begin(s.vec), std::end(s.vec), t.vec);
  std::copy(next_vec.begin(), next_vec.end(), t.next_vec);
  std::copy(action.begin(), action.end(), t.action);
  t.reward = reward;
  t.terminal = terminal;
  if (static_cast<int64_t>(transitions_.size()) < options_.capacity) {
    transitions_.push_back(std::move(t));
  } else {
    transitions_[static_cast<std::size_t>(inserted_ % options_.capacity)] = std::move(t);
  }
  ++inserted_;
  s.history.erase(s.history.begin());
  s.history.push_back(new_frame);
  std::copy(next_vec.begin(), next_vec.end(), s.vec);
  if (terminal || truncated) s.in_episode = false;
  return Status::Ok();
}

bool ReplayBuffer::Valid(const Transition& t) const {
  // A loop, not std::all_of: the analysis cannot see that a lambda runs under mu_.
  for (uint64_t id : t.frame_ids) {
    if (slot_id_[static_cast<std::size_t>(id % slot_id_.size())] != id) return false;
  }
  return true;
}

void ReplayBuffer::CopyStack(const Transition& t, int first, float* out) const {
  const obs::ObservationSpec& o = options_.observation;
  for (int f = 0; f < o.frames; ++f) {
    const uint64_t id = t.frame_ids[static_cast<std::size_t>(first + f)];
    const std::size_t slot = static_cast<std::size_t>(id % slot_id_.size());
    o.Decode(std::span<const uint8_t>(frames_).subspan(slot * frame_bytes_, frame_bytes_),
             std::span<float>(out + f * o.Pixels(), o.Pixels()));
  }
}

Expected<sac::Batch> ReplayBuffer::Sample(int n, std::mt19937_64* rng) const {
  MutexLock lock(&mu_);
  if (transitions_.empty()) return FailedPrecondition("replay: sampling an empty buffer");
  sac::Batch b;
  const auto stacked = static_cast<Eigen::Index>(options_.observation.StackValues());
  b.frames.resize(n, stacked);
  b.next_frames.resize(n, stacked);
  b.vec.resize(n, obs::kVectorObsDim);
  b.next_vec.resize(n, obs::kVectorObsDim);
  b.action.resize(n, obs::kActionDim);
  b.reward.resize(n, 1);
  b.not_done.resize(n, 1);
  std::uniform_int_distribution<std::size_t> pick(0, transitions_.size() - 1);
  for (int i = 0; i < n; ++i) {
    const Transition* t = nullptr;
    for (int attempt = 0; attempt < 64 && t == nullptr; ++attempt) {
      const Transition& candidate = transitions_[pick(*rng)];
      if (Valid(candidate)) t = &candidate;
    }
    if (t == nullptr)
      return Internal("replay: no transition with intact frames in 64 draws (frame_capacity too small)");
    CopyStack(*t, 0, b.frames.row(i).data());
    CopyStack(*t, 1, b.next_frames.row(i).data());
    for (int d = 0; d < obs::kVectorObsDim; ++d) {
      b.vec(i, d) = t->vec[d];
      b.next_vec(i, d) = t->next_vec[d];
    }
    for (int d = 0; d < obs::kActionDim; ++d) b.action(i, d) = t->action[d];
    b.reward(i, 0) = t->reward;
    b.not_done(i, 0) = t->terminal ? 0.0f : 1.0f;
  }
  return b;
}

int64_t ReplayBuffer::size() const {
  MutexLock lock(&mu_);
  return static_cast<int64_t>(transitions_.size());
}

int64_t ReplayBuffer::inserted() const {
  MutexLock lock(&mu_);
  return inserted_;
}

}  // namespace cfsnav::learner::replay
