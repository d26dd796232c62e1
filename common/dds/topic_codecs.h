// The conversions between cfsnav's plain messages (messages.h) and the IDL-generated wire
// types, one codec per topic: its wire type, descriptor, name, QoS profile, ToWire and FromWire.
// Internal to common/dds (topics.cc uses them); the fuzzers of tests/fuzz feed FromWire with
// what a hostile sender could put in a sample. A codec owns the scratch buffers its conversions
// fill and the returned message borrows: one codec per endpoint, used by one thread.
#pragma once

#include <algorithm>
#include <array>
#include <span>
#include <vector>

#include "actor_status.h"
#include "common/dds/dds.h"
#include "common/dds/messages.h"
#include "policy_broadcast.h"
#include "transitions.h"

namespace cfsnav::dds {

template <typename T>
std::span<const T> View(const T* buffer, uint32_t length) {
  return buffer == nullptr ? std::span<const T>() : std::span<const T>(buffer, length);
}

template <typename Seq, typename T>
void Borrow(std::span<const T> from, Seq* seq) {
  seq->_length = seq->_maximum = static_cast<uint32_t>(from.size());
  seq->_buffer = const_cast<T*>(from.data());  // Cyclone only reads it during the write
  seq->_release = false;
}

// One implementation per topic: the wire type, its descriptor, its name, its profile, and the
// two conversions.
struct TransitionsTopic {
  using Wire = cfsnav_msg_TransitionBatch;
  // The IDL's fixed arrays (idl/transitions.idl) are the observation's and the action's sizes.
  static_assert(sizeof(cfsnav_msg_UavStep::first_vec) == sizeof(float) * obs::kVectorObsDim);
  static_assert(sizeof(cfsnav_msg_UavStep::next_vec) == sizeof(float) * obs::kVectorObsDim);
  static_assert(sizeof(cfsnav_msg_UavStep::action) == sizeof(float) * obs::kActionDim);
  using Msg = TransitionBatchMsg;
  static constexpr const char* kName = "/transitions";
  static constexpr Profile kProfile = Profile::kTransitions;
  static const dds_topic_descriptor_t* Desc() { return &cfsnav_msg_TransitionBatch_desc; }
  std::vector<cfsnav_msg_UavStep> wire_steps;
  std::vector<uint8_t> frames;
  std::vector<UavStepMsg> steps;

  void ToWire(const Msg& m, Wire* w) {
    wire_steps.resize(m.steps.size());
    frames.clear();
    for (std::size_t i = 0; i < m.steps.size(); ++i) {
      const UavStepMsg& s = m.steps[i];
      cfsnav_msg_UavStep& o = wire_steps[i];
      o = cfsnav_msg_UavStep{};
      o.uav = s.uav;
      o.episode_start = s.episode_start;
      if (s.episode_start) frames.insert(frames.end(), s.first_frame.begin(), s.first_frame.end());
      frames.insert(frames.end(), s.next_frame.begin(), s.next_frame.end());
      std::copy(s.first_vec.begin(), s.first_vec.end(), o.first_vec);
      std::copy(s.action.begin(), s.action.end(), o.action);
      o.reward = s.reward;
      o.terminal = s.terminal;
      o.truncated = s.truncated;
      std::copy(s.next_vec.begin(), s.next_vec.end(), o.next_vec);
    }
    *w = Wire{};
    w->schema_version = m.schema_version;
    w->actor_id = m.actor_id;
    w->seq = m.seq;
    w->policy_version = m.policy_version;
    w->height = m.height;
    w->width = m.width;
    w->depth_bits = m.depth_bits;
    Borrow(std::span<const cfsnav_msg_UavStep>(wire_steps), &w->steps);
    Borrow(std::span<const uint8_t>(frames), &w->frames);
  }
  // Frames are cut from `frames` by the declared shape. When their total is not what the steps
  // declare, every frame is left empty, so that CheckTransitions refuses the batch (kShape).
  Msg FromWire(const Wire& w) {
    const auto wire = View(w.steps._buffer, w.steps._length);
    const auto all_frames = View(w.frames._buffer, w.frames._length);
    const std::size_t frame_bytes = obs::FrameBytes(w.height, w.width, w.depth_bits);
    std::size_t expected = 0;
    for (const cfsnav_msg_UavStep& s : wire) expected += (s.episode_start ? 2 : 1) * frame_bytes;
    const bool framed = expected == all_frames.size();
    std::size_t at = 0;
    const auto next = [&] {
      if (!framed) return std::span<const uint8_t>();
      at += frame_bytes;
      return all_frames.subspan(at - frame_bytes, frame_bytes);
    };
    steps.resize(wire.size());
    for (std::size_t i = 0; i < wire.size(); ++i) {
      const cfsnav_msg_UavStep& s = wire[i];
      UavStepMsg& o = steps[i];
      o.uav = s.uav;
      o.episode_start = s.episode_start;
      o.first_frame = s.episode_start ? next() : std::span<const uint8_t>();
      std::copy(std::begin(s.first_vec), std::end(s.first_vec), o.first_vec.begin());
      std::copy(std::begin(s.action), std::end(s.action), o.action.begin());
      o.reward = s.reward;
      o.terminal = s.terminal;
      o.truncated = s.truncated;
      std::copy(std::begin(s.next_vec), std::end(s.next_vec), o.next_vec.begin());
      o.next_frame = next();
    }
    return {w.schema_version, w.actor_id, w.seq, w.policy_version, w.height, w.width, w.depth_bits, steps};
  }
};

struct PolicyTopic {
  using Wire = cfsnav_msg_PolicyParameters;
  using Msg = PolicyMsg;
  static constexpr const char* kName = "/policy";
  static constexpr Profile kProfile = Profile::kPolicy;
  static const dds_topic_descriptor_t* Desc() { return &cfsnav_msg_PolicyParameters_desc; }
  void ToWire(const Msg& m, Wire* w) {
    *w = Wire{};
    w->schema_version = m.schema_version;
    w->version = m.version;
    w->learner_step = m.learner_step;
    w->fingerprint = m.fingerprint;
    w->crc32 = m.crc32;
    Borrow(m.data, &w->data);
    w->published_unix_ns = m.published_unix_ns;
    w->incarnation = m.incarnation;
    w->incarnation_started_unix_ns = m.incarnation_started_unix_ns;
  }
  Msg FromWire(const Wire& w) {
    return {w.schema_version,    w.version,     w.learner_step,
            w.fingerprint,       w.crc32,       View(w.data._buffer, w.data._length),
            w.published_unix_ns, w.incarnation, w.incarnation_started_unix_ns};
  }
};

struct StatusTopic {
  using Wire = cfsnav_msg_ActorStatus;
  using Msg = ActorStatusMsg;
  static constexpr const char* kName = "/actor_status";
  static constexpr Profile kProfile = Profile::kStatus;
  static const dds_topic_descriptor_t* Desc() { return &cfsnav_msg_ActorStatus_desc; }
  // The wire's field of each of metrics::kEndings, in that order (the IDL spells them).
  static constexpr std::array<double Wire::*, metrics::kEndingCount> kEndingFields = {
      &Wire::uav_collision_rate,  &Wire::obstacle_collision_rate, &Wire::scenery_collision_rate,
      &Wire::ground_contact_rate, &Wire::left_volume_rate,        &Wire::timeout_rate};
  void ToWire(const Msg& m, Wire* w) {
    *w = Wire{};
    w->schema_version = m.schema_version;
    w->actor_id = m.actor_id;
    w->host = const_cast<char*>(m.host.c_str());
    w->env_steps = m.env_steps;
    w->episodes = m.episodes;
    w->steps_per_second = m.steps_per_second;
    w->policy_version = m.policy_version;
    w->success_rate = m.success_rate;
    w->spl = m.spl;
    w->extra_distance = m.extra_distance;
    w->average_speed = m.average_speed;
    w->episode_return = m.episode_return;
    w->policy_latency_ms = m.policy_latency_ms;
    for (int k = 0; k < metrics::kEndingCount; ++k) w->*kEndingFields[k] = m.ending_rate[k];
    w->policy_incarnation = m.policy_incarnation;
    w->seconds_policy = m.seconds.policy;
    w->seconds_physics = m.seconds.physics;
    w->seconds_camera = m.seconds.camera;
    w->seconds_reward = m.seconds.reward;
    w->seconds_transport = m.seconds.transport;
    w->seconds_held_back = m.seconds.held_back;
    w->seconds_other = m.seconds.other;
  }
  Msg FromWire(const Wire& w) {
    Msg m;
    m.schema_version = w.schema_version;
    m.actor_id = w.actor_id;
    m.host = w.host == nullptr ? std::string() : std::string(w.host);
    m.env_steps = w.env_steps;
    m.episodes = w.episodes;
    m.policy_version = w.policy_version;
    m.steps_per_second = w.steps_per_second;
    m.success_rate = w.success_rate;
    m.spl = w.spl;
    m.extra_distance = w.extra_distance;
    m.average_speed = w.average_speed;
    m.episode_return = w.episode_return;
    m.policy_latency_ms = w.policy_latency_ms;
    for (int k = 0; k < metrics::kEndingCount; ++k) m.ending_rate[k] = w.*kEndingFields[k];
    m.policy_incarnation = w.policy_incarnation;
    m.seconds.policy = w.seconds_policy;
    m.seconds.physics = w.seconds_physics;
    m.seconds.camera = w.seconds_camera;
    m.seconds.reward = w.seconds_reward;
    m.seconds.transport = w.seconds_transport;
    m.seconds.held_back = w.seconds_held_back;
    m.seconds.other = w.seconds_other;
    return m;
  }
};

}  // namespace cfsnav::dds
