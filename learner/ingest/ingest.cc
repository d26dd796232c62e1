#include "learner/ingest/ingest.h"

#include <algorithm>

namespace cfsnav::learner::ingest {

using namespace std::chrono_literals;

Ingest::Ingest(dds::Subscriber<dds::TransitionBatchMsg>* input, replay::ReplayBuffer* replay,
               replay::RateLimiter* limiter, dds::BatchExpectation expect)
    : input_(input), replay_(replay), limiter_(limiter), expect_(expect) {}

IngestCounters Ingest::counters() const {
  MutexLock lock(&mu_);
  return counters_;
}

std::map<uint32_t, uint64_t> Ingest::LastSeqs() const {
  MutexLock lock(&mu_);
  return last_seq_;
}

void Ingest::ResumeSeqs(std::map<uint32_t, uint64_t> last_seq) {
  MutexLock lock(&mu_);
  last_seq_ = std::move(last_seq);
}

Status Ingest::PollOnce(std::chrono::milliseconds timeout, const std::atomic<bool>& stop) {
  Status admitted;
  auto taken = input_->Take(timeout, 1, [&](const dds::TransitionBatchMsg& b) { admitted = Admit(b, stop); });
  if (!taken.ok()) return taken.status().code() == StatusCode::kDeadlineExceeded ? Status::Ok() : taken.status();
  return admitted;
}

Status Ingest::Admit(const dds::TransitionBatchMsg& b, const std::atomic<bool>& stop) {
  // Checks first: a refused batch is anyone's word, so it moves no actor's sequence and ends
  // none of its episodes (one carrying a real actor's id and a seq jump would otherwise cut
  // them). The accepted batch after refused ones of the same actor counts them as a gap.
  const dds::Rejection why = dds::CheckTransitions(b, expect_);
  if (why != dds::Rejection::kNone) {
    MutexLock lock(&mu_);
    ++counters_.refused[static_cast<int>(why)];
    return Status::Ok();
  }
  uint64_t gaps = 0, restarts = 0;
  {
    MutexLock lock(&mu_);
    if (auto it = last_seq_.find(b.actor_id); it != last_seq_.end()) {
      if (b.seq > it->second) {
        gaps = b.seq - it->second - 1;
      } else {
        restarts = 1;
      }
    }
    last_seq_[b.actor_id] = b.seq;
    counters_.seq_gaps += gaps;
    counters_.actor_restarts += restarts;
  }
  if (gaps > 0 || restarts > 0) {
    replay_->EndEpisodes(static_cast<uint64_t>(b.actor_id) << 16, (static_cast<uint64_t>(b.actor_id) + 1) << 16);
  }
  // Steps of an episode this learner never saw start (it restarted mid-episode) cannot enter
  // replay; they are not counted as inserts, so the limiter never admits samples of an empty
  // buffer. Only this thread changes which streams have an episode open.
  std::vector<bool> orphan(b.steps.size());
  std::map<uint64_t, bool> open;
  for (std::size_t i = 0; i < b.steps.size(); ++i) {
    const dds::UavStepMsg& step = b.steps[i];
    const uint64_t stream = (static_cast<uint64_t>(b.actor_id) << 16) | step.uav;
    auto [it, first] = open.try_emplace(stream, false);
    if (first) it->second = replay_->InEpisode(stream);
    if (step.episode_start) it->second = true;
    orphan[i] = !it->second;
    if (step.terminal || step.truncated) it->second = false;
  }
  const auto orphans = static_cast<uint64_t>(std::count(orphan.begin(), orphan.end(), true));
  // Held back while the learner is behind; no further batch is taken meanwhile.
  while (orphans < b.steps.size()) {
    const Status s = limiter_->AwaitAndInsert(static_cast<int64_t>(b.steps.size() - orphans), 100ms);
    if (s.ok()) break;
    if (s.code() != StatusCode::kDeadlineExceeded) return s;
    if (stop) return Cancelled("ingest stopped while held back by the rate limiter");
  }
  for (std::size_t i = 0; i < b.steps.size(); ++i) {
    if (orphan[i]) continue;
    const dds::UavStepMsg& step = b.steps[i];
    const uint64_t stream = (static_cast<uint64_t>(b.actor_id) << 16) | step.uav;
    if (step.episode_start) CFSNAV_RETURN_IF_ERROR(replay_->StartEpisode(stream, step.first_frame, step.first_vec));
    CFSNAV_RETURN_IF_ERROR(
        replay_->Add(stream, step.action, step.reward, step.terminal, step.truncated, step.next_frame, step.next_vec));
  }
  MutexLock lock(&mu_);
  ++counters_.batches;
  counters_.steps += b.steps.size() - orphans;
  counters_.steps_by_actor[b.actor_id] += b.steps.size() - orphans;
  counters_.orphan_steps += orphans;
  return Status::Ok();
}

}  // namespace cfsnav::learner::ingest
