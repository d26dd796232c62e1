// The cfsnav topics' messages as plain C++ (no Cyclone types): what the actor and the learner
// build and read. Spans borrow memory: when publishing, the caller's buffers, valid for the
// call; when receiving, the DDS loan, valid inside the visit callback only (copy what you keep).
// Value types; thread-compatible.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>

#include "common/metrics/episode_outcome.h"
#include "common/obs/observation_spec.h"

namespace cfsnav::dds {

inline constexpr uint32_t kSchemaVersion = 2;  // 2: frames in one sequence per batch

struct UavStepMsg {
  uint16_t uav = 0;
  bool episode_start = false;
  std::span<const uint8_t> first_frame;               // with episode_start: the first observation's frame
  std::array<float, obs::kVectorObsDim> first_vec{};  // goal in body frame, velocity
  std::array<float, obs::kActionDim> action{};
  float reward = 0;
  bool terminal = false, truncated = false;
  std::array<float, obs::kVectorObsDim> next_vec{};
  std::span<const uint8_t> next_frame;  // one frame of the declared shape (obs::ObservationSpec::Encode)
};

struct TransitionBatchMsg {
  uint32_t schema_version = kSchemaVersion;
  uint32_t actor_id = 0;
  uint64_t seq = 0, policy_version = 0;
  uint16_t height = 0, width = 0;
  uint8_t depth_bits = 8;
  std::span<const UavStepMsg> steps;
  // Not on the wire: the partition of the writer that sent it, as the reader saw it (topics.h);
  // a batch is its writer's only when this is ActorPartition(actor_id).
  std::string writer_partition;
};

struct PolicyMsg {
  uint32_t schema_version = kSchemaVersion;
  uint64_t version = 0, learner_step = 0, fingerprint = 0;
  uint32_t crc32 = 0;
  std::span<const float> data;
  int64_t published_unix_ns = 0;
  uint64_t incarnation = 0;
  int64_t incarnation_started_unix_ns = 0;
};

struct ActorStatusMsg {
  uint32_t schema_version = kSchemaVersion;
  uint32_t actor_id = 0;
  std::string host;
  uint64_t env_steps = 0, episodes = 0, policy_version = 0;
  double steps_per_second = 0, success_rate = 0, spl = 0, extra_distance = 0, average_speed = 0, episode_return = 0;
  double policy_latency_ms = 0;
  // Fractions of the recent UAV-episodes that ended so: ending_rate[k] is metrics::kEndings[k]'s.
  std::array<double, metrics::kEndingCount> ending_rate{};
  uint64_t policy_incarnation = 0;
  // The actor loop's time profile, wall seconds since it started (actor_status.idl).
  struct Seconds {
    double policy = 0, physics = 0, camera = 0, reward = 0, transport = 0, held_back = 0, other = 0;
  } seconds;
};

}  // namespace cfsnav::dds
