// The bytes a fuzzer (or a corpus file) chooses, read as the ActorStatus samples Cyclone would
// hand the learner: every field, the host's bytes and any double's bit pattern (NaN,
// infinities) included, through StatusTopic::FromWire. actor_status_fuzz and telemetry_test's
// corpus replay both read a file with it, so a file means the same statuses to both. Plain
// C++ (no libFuzzer header): the unit-test tree builds it with gcc.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "common/dds/topic_codecs.h"

namespace cfsnav::fuzz {

// Reads values from the front of a byte string; past its end every value is 0.
class ByteReader {
 public:
  ByteReader(const uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  bool empty() const { return at_ >= size_; }
  template <typename T>
  T Take() {
    T v{};
    const std::size_t n = std::min(sizeof v, size_ - std::min(at_, size_));
    if (n > 0) std::memcpy(&v, data_ + at_, n);
    at_ += sizeof v;
    return v;
  }
  std::string TakeString() {
    const std::size_t length = Take<uint16_t>() % 512;  // past kMaxHostLength, to be refused
    std::string s;
    for (std::size_t i = 0; i < length && !empty(); ++i) {
      const char c = static_cast<char>(data_[at_++]);
      if (c != '\0') s.push_back(c);  // the wire's host is a C string
    }
    return s;
  }

 private:
  const uint8_t* data_;
  std::size_t size_, at_ = 0;
};

// Statuses until the bytes run out, at most 64.
inline std::vector<dds::ActorStatusMsg> ActorStatusesFromBytes(const uint8_t* data, std::size_t size) {
  ByteReader in(data, size);
  std::vector<dds::ActorStatusMsg> out;
  dds::StatusTopic codec;
  while (!in.empty() && out.size() < 64) {
    cfsnav_msg_ActorStatus w{};
    w.schema_version = in.Take<uint8_t>() % 4 == 0 ? in.Take<uint32_t>() : dds::kSchemaVersion;
    w.actor_id = in.Take<uint8_t>() % 2 == 0 ? in.Take<uint8_t>() % 8 : in.Take<uint32_t>();
    const std::string host = in.TakeString();
    w.host = const_cast<char*>(host.c_str());
    w.env_steps = in.Take<uint64_t>();
    w.episodes = in.Take<uint64_t>();
    w.steps_per_second = in.Take<double>();
    w.policy_version = in.Take<uint64_t>();
    w.success_rate = in.Take<double>();
    w.spl = in.Take<double>();
    w.extra_distance = in.Take<double>();
    w.average_speed = in.Take<double>();
    w.episode_return = in.Take<double>();
    w.policy_latency_ms = in.Take<double>();
    w.uav_collision_rate = in.Take<double>();
    w.obstacle_collision_rate = in.Take<double>();
    w.scenery_collision_rate = in.Take<double>();
    w.ground_contact_rate = in.Take<double>();
    w.left_volume_rate = in.Take<double>();
    w.timeout_rate = in.Take<double>();
    w.policy_incarnation = in.Take<uint64_t>();
    w.seconds_policy = in.Take<double>();
    w.seconds_physics = in.Take<double>();
    w.seconds_camera = in.Take<double>();
    w.seconds_reward = in.Take<double>();
    w.seconds_transport = in.Take<double>();
    w.seconds_held_back = in.Take<double>();
    w.seconds_other = in.Take<double>();
    out.push_back(codec.FromWire(w));
  }
  return out;
}

}  // namespace cfsnav::fuzz
