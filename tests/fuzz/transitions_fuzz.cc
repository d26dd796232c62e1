// Fuzzes what the learner does with a transition batch from the network: the wire struct as
// Cyclone hands it over (any lengths and values) and its writer's partition,
// TransitionsTopic::FromWire, then Ingest (CheckTransitions, seq accounting, the rate limiter,
// episodes into replay), then sampling a
// training batch from replay as the trainer does. The input chooses every field; it may choose
// the learner's image shape, step count and a frames length that matches the steps, so that
// the checks after those are reached too.
// Properties: no crash, leak or hang; whatever replay hands the trainer is finite, frames in
// [0, 1], actions in [-1, 1], rewards and velocities inside the config's obs::TransitionBounds.
#include <fuzzer/FuzzedDataProvider.h>

#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <random>
#include <vector>

#include "common/dds/topic_codecs.h"
#include "common/dds/topics.h"
#include "common/obs/transition_bounds.h"
#include "learner/ingest/ingest.h"

namespace {

using namespace cfsnav;

constexpr uint16_t kSide = 8;
constexpr int kUavs = 3, kStepsPerBatch = 4, kStack = 2, kBatch = 8;

// The input's one sample, as a subscriber that has exactly it to give.
class OneSample : public dds::Subscriber<dds::TransitionBatchMsg> {
 public:
  const dds::TransitionBatchMsg* msg = nullptr;
  Expected<int> Take(std::chrono::milliseconds, int max,
                     const std::function<void(const dds::TransitionBatchMsg&)>& visit) override {
    if (msg == nullptr || max < 1) return DeadlineExceeded("no sample");
    visit(*std::exchange(msg, nullptr));
    return 1;
  }
};

struct Fixture {
  const obs::ObservationSpec observation{.frames = kStack, .height = kSide, .width = kSide, .depth_bits = 8};
  learner::replay::ReplayBuffer replay{
      learner::replay::ReplayOptions{.capacity = 64, .frame_capacity = 0, .observation = observation}};
  // Never holds ingest back: no trainer samples here.
  learner::replay::RateLimiter limiter{
      learner::replay::RateLimiterOptions{.samples_per_insert = 1, .min_size_to_sample = 1, .error_buffer = 1e15}};
  OneSample input;
  const obs::TransitionBounds bounds = obs::TransitionBounds::FromConfig(config::Config{});
  learner::ingest::Ingest ingest{&input, &replay, &limiter,
                                 dds::BatchExpectation{observation, kUavs* kStepsPerBatch, kUavs, bounds}};
  std::mt19937_64 rng{1};
  std::atomic<bool> stop{false};
};

float AnyFloat(FuzzedDataProvider& in) {
  if (in.ConsumeBool()) return in.ConsumeFloatingPointInRange<float>(-2.0f, 2.0f);
  const uint32_t bits = in.ConsumeIntegral<uint32_t>();  // NaN, infinities, denormals, ...
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

void Check(bool ok) {
  if (!ok) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  static Fixture* fixture = new Fixture();
  FuzzedDataProvider in(data, size);
  cfsnav_msg_TransitionBatch wire{};
  wire.schema_version = in.ConsumeBool() ? dds::kSchemaVersion : in.ConsumeIntegral<uint32_t>();
  wire.actor_id = in.ConsumeIntegralInRange<uint32_t>(0, 3);
  wire.seq = in.ConsumeBool() ? in.ConsumeIntegralInRange<uint64_t>(0, 16) : in.ConsumeIntegral<uint64_t>();
  wire.policy_version = in.ConsumeIntegral<uint64_t>();
  const bool right_shape = in.ConsumeBool();
  wire.height = right_shape ? kSide : in.ConsumeIntegral<uint16_t>();
  wire.width = right_shape ? kSide : in.ConsumeIntegral<uint16_t>();
  wire.depth_bits = right_shape ? 8 : in.ConsumeIntegral<uint8_t>();
  std::vector<cfsnav_msg_UavStep> steps(in.ConsumeIntegralInRange<std::size_t>(0, kUavs * kStepsPerBatch + 2));
  std::size_t frames_needed = 0;
  for (cfsnav_msg_UavStep& s : steps) {
    s.uav = in.ConsumeBool() ? in.ConsumeIntegralInRange<uint16_t>(0, kUavs - 1) : in.ConsumeIntegral<uint16_t>();
    s.episode_start = in.ConsumeBool();
    for (float& v : s.first_vec) v = AnyFloat(in);
    for (float& v : s.action) v = AnyFloat(in);
    s.reward = AnyFloat(in);
    s.terminal = in.ConsumeBool();
    s.truncated = in.ConsumeBool();
    for (float& v : s.next_vec) v = AnyFloat(in);
    frames_needed += (s.episode_start ? 2 : 1) * obs::FrameBytes(wire.height, wire.width, wire.depth_bits);
  }
  const std::size_t frames_length = in.ConsumeBool() ? std::min<std::size_t>(frames_needed, 1 << 20)
                                                     : in.ConsumeIntegralInRange<std::size_t>(0, 4096);
  std::vector<uint8_t> frames = in.ConsumeBytes<uint8_t>(frames_length);
  frames.resize(frames_length, 0);
  wire.steps._buffer = steps.empty() ? nullptr : steps.data();
  wire.steps._length = wire.steps._maximum = static_cast<uint32_t>(steps.size());
  wire.frames._buffer = frames.empty() ? nullptr : frames.data();
  wire.frames._length = wire.frames._maximum = static_cast<uint32_t>(frames.size());

  dds::TransitionsTopic codec;
  dds::TransitionBatchMsg msg = codec.FromWire(wire);
  // What the reader saw of the writer: mostly the partition of the actor the batch claims.
  msg.writer_partition = in.ConsumeBool() ? dds::ActorPartition(wire.actor_id) : in.ConsumeRandomLengthString(16);
  fixture->input.msg = &msg;
  const Status polled = fixture->ingest.PollOnce(std::chrono::milliseconds(0), fixture->stop);
  Check(polled.ok() || polled.code() == StatusCode::kDeadlineExceeded);

  if (fixture->replay.size() >= kBatch) {
    auto batch = fixture->replay.Sample(kBatch, &fixture->rng);
    Check(batch.ok());
    Check(batch->frames.allFinite() && batch->vec.allFinite() && batch->reward.allFinite() &&
          batch->next_frames.allFinite() && batch->next_vec.allFinite() && batch->not_done.allFinite());
    Check(batch->frames.minCoeff() >= 0 && batch->frames.maxCoeff() <= 1);
    Check(batch->action.allFinite() && batch->action.cwiseAbs().maxCoeff() <= 1);
    Check(batch->reward.cwiseAbs().maxCoeff() <= fixture->bounds.max_abs_reward);
    for (int d = 0; d < 3; ++d) {
      Check(batch->vec.col(3 + d).cwiseAbs().maxCoeff() <= fixture->bounds.max_abs_velocity[d]);
      Check(batch->next_vec.col(3 + d).cwiseAbs().maxCoeff() <= fixture->bounds.max_abs_velocity[d]);
    }
  }
  return 0;
}
