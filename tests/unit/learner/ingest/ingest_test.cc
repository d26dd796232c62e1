#include "learner/ingest/ingest.h"

#include <unistd.h>

#include <cmath>
#include <map>

#include <gtest/gtest.h>

namespace cfsnav::learner::ingest {
namespace {

using namespace std::chrono_literals;

constexpr int kH = 4, kW = 5;
constexpr obs::ObservationSpec kObservation{.frames = 2, .height = kH, .width = kW, .depth_bits = 8};

class IngestTest : public ::testing::Test {
 protected:
  void SetUp() override {
    config::TransportConfig transport;  // the loopback default, a domain of this test's own
    transport.set_domain_id(1 + (static_cast<int>(::getpid()) * 17 + 3) % 200);
    transport.set_topic_prefix("ingest");
    transport.set_transitions_queue_depth(64);
    transport.set_max_blocking_time_ms(500);
    auto c = dds::Connection::Open(transport, "ingest-test");
    ASSERT_TRUE(c.ok()) << c.status().message();
    connection_ = std::move(*c);
    auto sub = dds::Subscriber<dds::TransitionBatchMsg>::Create(connection_.get());
    ASSERT_TRUE(sub.ok());
    subscriber_ = std::move(*sub);
    frame_.assign(kH * kW, 9);
  }

  // A batch of `n` steps of UAV 0 of `actor`; the first one opens an episode when `start`.
  dds::TransitionBatchMsg Batch(uint32_t actor, uint64_t seq, int n, bool start) {
    steps_.assign(n, dds::UavStepMsg{});
    for (int i = 0; i < n; ++i) {
      steps_[i].next_frame = frame_;
      steps_[i].action = {0.1f, -0.2f, 0.3f};
    }
    if (start) {
      steps_[0].episode_start = true;
      steps_[0].first_frame = frame_;
    }
    dds::TransitionBatchMsg b;
    b.actor_id = actor;
    b.seq = seq;
    b.height = kH;
    b.width = kW;
    b.steps = steps_;
    return b;
  }

  // Publishes `b` as its actor does: in the actor's partition (a writer of each actor's, made
  // on its first batch).
  void Send(const dds::TransitionBatchMsg& b) { SendAs(b.actor_id, b); }
  // Publishes `b` from actor `writer`'s partition, whatever actor it claims to be.
  void SendAs(uint32_t writer, const dds::TransitionBatchMsg& b) {
    auto& publisher = publishers_[writer];
    if (publisher == nullptr) {
      auto created = dds::Publisher<dds::TransitionBatchMsg>::Create(connection_.get(), writer);
      ASSERT_TRUE(created.ok()) << created.status().message();
      publisher = std::move(*created);
    }
    ASSERT_TRUE(publisher->Write(b).ok());
  }

  std::unique_ptr<dds::Connection> connection_;
  std::map<uint32_t, std::unique_ptr<dds::Publisher<dds::TransitionBatchMsg>>> publishers_;
  std::unique_ptr<dds::Subscriber<dds::TransitionBatchMsg>> subscriber_;
  std::vector<uint8_t> frame_;
  std::vector<dds::UavStepMsg> steps_;
};

uint64_t Taken(const IngestCounters& c) {
  uint64_t refused = 0;
  for (uint64_t r : c.refused) refused += r;
  return c.batches + refused;
}

TEST_F(IngestTest, ValidBatchesReachReplayAndEveryRogueOneIsRefusedAndCounted) {
  replay::ReplayBuffer replay({.capacity = 1000, .observation = kObservation});
  replay::RateLimiter limiter({.samples_per_insert = 1, .min_size_to_sample = 1, .error_buffer = 1e9});
  Ingest ingest(subscriber_.get(), &replay, &limiter, {kObservation, 100, 1});
  const std::atomic<bool> stop{false};

  Send(Batch(1, 0, 3, true));  // valid
  auto nan = Batch(1, 1, 2, false);
  steps_[1].reward = std::nanf("");
  Send(nan);  // NaN
  auto schema = Batch(1, 2, 2, false);
  schema.schema_version = 99;
  Send(schema);                   // wrong schema
  Send(Batch(1, 3, 101, false));  // oversized
  auto shape = Batch(1, 4, 2, false);
  shape.width = kW + 1;
  Send(shape);  // wrong image size
  auto bounds = Batch(1, 5, 2, false);
  steps_[0].action[2] = 7.0f;
  Send(bounds);                           // action out of bounds
  Send(Batch(1, 9, 2, false));            // valid, after a gap of 3: its episode lost steps, orphans
  Send(Batch(2, 0, 2, false));            // valid, but its episode start was never seen
  Send(Batch(1, 0, 1, true));             // actor 1 restarted
  auto rejoined = Batch(3, 0, 3, false);  // an unseen episode ends, the next is seen whole
  steps_[0].truncated = true;
  steps_[1].episode_start = true;
  steps_[1].first_frame = frame_;
  Send(rejoined);
  for (int i = 0; i < 200 && Taken(ingest.counters()) < 10; ++i) ASSERT_TRUE(ingest.PollOnce(100ms, stop).ok());

  const IngestCounters c = ingest.counters();
  EXPECT_EQ(c.batches, 5u);
  EXPECT_EQ(c.refused[static_cast<int>(dds::Rejection::kNonFinite)], 1u);
  EXPECT_EQ(c.refused[static_cast<int>(dds::Rejection::kSchemaVersion)], 1u);
  EXPECT_EQ(c.refused[static_cast<int>(dds::Rejection::kOversized)], 1u);
  EXPECT_EQ(c.refused[static_cast<int>(dds::Rejection::kShape)], 1u);
  EXPECT_EQ(c.refused[static_cast<int>(dds::Rejection::kActionBounds)], 1u);
  EXPECT_EQ(c.seq_gaps, 8u);  // 1-8: the refused batches 1-5 never counted as arrived
  EXPECT_EQ(c.actor_restarts, 1u);
  EXPECT_EQ(c.orphan_steps, 2u + 2u + 1u);  // actor 1's after the gap, actor 2's, actor 3's first
  EXPECT_EQ(c.steps, 3u + 1u + 2u);         // actor 1: 3, then 1 after its restart; actor 3: 2
  EXPECT_EQ(replay.size(), 6);
  // Orphans never reach replay, so they are not inserts: the limiter cannot admit samples of
  // an empty buffer after a learner restart.
  EXPECT_EQ(limiter.inserts(), replay.size());
}

// A refused batch carrying a real actor's id and a seq far ahead: before the checks came first
// it ended that actor's open episodes and moved its sequence, so its next real batch was a
// "restart" and its steps orphans. Now the actor's episode goes on as if it had never come; so
// it does after a well-formed batch under its id from another actor's partition.
TEST_F(IngestTest, ARefusedBatchUnderARealActorsIdLeavesItsEpisodesAndSequenceAlone) {
  replay::ReplayBuffer replay({.capacity = 1000, .observation = kObservation});
  replay::RateLimiter limiter({.samples_per_insert = 1, .min_size_to_sample = 1, .error_buffer = 1e9});
  Ingest ingest(subscriber_.get(), &replay, &limiter, {kObservation, 100, 1});
  const std::atomic<bool> stop{false};
  Send(Batch(4, 0, 2, true));  // actor 4's episode opens
  auto forged = Batch(4, 1000, 1, false);
  steps_[0].reward = std::nanf("");
  Send(forged);
  auto other_uav = Batch(4, 2000, 1, false);
  steps_[0].uav = 1;  // actor 4 flies one UAV
  Send(other_uav);
  SendAs(5, Batch(4, 3000, 1, false));  // well-formed, but from actor 5's partition
  Send(Batch(4, 1, 2, false));          // the real next batch
  for (int i = 0; i < 200 && Taken(ingest.counters()) < 5; ++i) ASSERT_TRUE(ingest.PollOnce(100ms, stop).ok());
  const IngestCounters c = ingest.counters();
  EXPECT_EQ(c.batches, 2u);
  EXPECT_EQ(c.refused[static_cast<int>(dds::Rejection::kNonFinite)], 1u);
  EXPECT_EQ(c.refused[static_cast<int>(dds::Rejection::kShape)], 1u);
  EXPECT_EQ(c.refused[static_cast<int>(dds::Rejection::kIdentity)], 1u);
  EXPECT_EQ(c.seq_gaps, 0u);
  EXPECT_EQ(c.actor_restarts, 0u);
  EXPECT_EQ(c.orphan_steps, 0u);
  EXPECT_EQ(c.steps, 4u);
  EXPECT_TRUE(replay.InEpisode(uint64_t{4} << 16));
  EXPECT_EQ(ingest.LastSeqs().at(4), 1u);
}

TEST_F(IngestTest, HeldBackByTheRateLimiterItTakesNothingMoreAndStopsOnRequest) {
  replay::ReplayBuffer replay({.capacity = 1000, .observation = kObservation});
  // No room beyond the first 2 inserts until something is sampled.
  replay::RateLimiter limiter({.samples_per_insert = 1, .min_size_to_sample = 2, .error_buffer = 0});
  Ingest ingest(subscriber_.get(), &replay, &limiter, {kObservation, 100, 1});
  std::atomic<bool> stop{false};
  Send(Batch(1, 0, 2, true));
  Send(Batch(1, 1, 2, false));
  for (int i = 0; i < 100 && ingest.counters().batches < 1; ++i) ASSERT_TRUE(ingest.PollOnce(100ms, stop).ok());
  ASSERT_EQ(ingest.counters().batches, 1u);
  stop = true;
  EXPECT_EQ(ingest.PollOnce(1000ms, stop).code(), StatusCode::kCancelled);
  EXPECT_EQ(replay.size(), 2);  // the held-back batch did not enter replay
}

}  // namespace
}  // namespace cfsnav::learner::ingest
