#include "common/dds/wire.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "common/dds/topics.h"
#include "common/util/crc32.h"

namespace cfsnav::dds {
namespace {

template <std::size_t N>
bool Finite(const std::array<float, N>& v) {
  for (float x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

// A vector observation (goal in the body frame, then velocity) inside `b`; finite already.
bool WithinBounds(const std::array<float, obs::kVectorObsDim>& v, const obs::TransitionBounds& b) {
  if (std::hypot(double{v[0]}, double{v[1]}, double{v[2]}) > b.max_goal_distance) return false;
  for (int d = 0; d < 3; ++d) {
    if (std::abs(double{v[3 + d]}) > b.max_abs_velocity[d]) return false;
  }
  return true;
}

}  // namespace

int64_t UnixNanosNow() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

LearnerIncarnation LearnerIncarnation::Draw() {
  std::random_device entropy;
  std::uniform_int_distribution<uint64_t> any(1, std::numeric_limits<uint64_t>::max());
  return {any(entropy), UnixNanosNow()};
}

PolicyMsg PackPolicy(const LearnerIncarnation& incarnation, uint64_t version, uint64_t learner_step,
                     uint64_t fingerprint, std::span<const float> data) {
  PolicyMsg m;
  m.version = version;
  m.learner_step = learner_step;
  m.fingerprint = fingerprint;
  m.crc32 = Crc32Of<float>(data);
  m.data = data;
  m.published_unix_ns = UnixNanosNow();
  m.incarnation = incarnation.id;
  m.incarnation_started_unix_ns = incarnation.started_unix_ns;
  return m;
}

Status CheckPolicy(const PolicyMsg& msg, uint64_t fingerprint, std::size_t size) {
  const std::string v = "policy version " + std::to_string(msg.version);
  if (msg.schema_version != kSchemaVersion) {
    return InvalidArgument(v + ": schema version " + std::to_string(msg.schema_version) + ", expected " +
                           std::to_string(kSchemaVersion));
  }
  if (msg.fingerprint != fingerprint) {
    return InvalidArgument(v + ": architecture fingerprint " + std::to_string(msg.fingerprint) +
                           " is not this network's " + std::to_string(fingerprint) +
                           " (learner and actor configs differ)");
  }
  if (msg.data.size() != size) {
    return InvalidArgument(v + ": " + std::to_string(msg.data.size()) + " parameters, expected " +
                           std::to_string(size));
  }
  if (Crc32Of<float>(msg.data) != msg.crc32) return DataLoss(v + ": CRC mismatch");
  // A diverged learner (or a hostile sender) must not make actors act on NaN weights.
  for (std::size_t i = 0; i < msg.data.size(); ++i) {
    if (!std::isfinite(msg.data[i])) return InvalidArgument(v + ": parameter " + std::to_string(i) + " is not finite");
  }
  return Status::Ok();
}

Status CheckPolicySuccession(const PolicyMsg& msg, const PolicyInUse& in_use, double max_versions_per_s,
                             int64_t now_unix_ns) {
  const std::string v =
      "policy version " + std::to_string(msg.version) + " of learner incarnation " + IncarnationName(msg.incarnation);
  if (msg.incarnation == 0) return InvalidArgument(v + ": no incarnation (a sender older than this actor?)");
  // Differences of int64 clocks as uint64: exact, and no signed overflow whatever a sender says.
  const auto later_by = [](int64_t a, int64_t b) -> uint64_t {
    return a > b ? static_cast<uint64_t>(a) - static_cast<uint64_t>(b) : 0;
  };
  if (const uint64_t ahead_ns = later_by(msg.incarnation_started_unix_ns, now_unix_ns);
      ahead_ns > static_cast<uint64_t>(kMaxLearnerClockAheadNs)) {
    return OutOfRange(v + ": started " + std::to_string(ahead_ns / 1000000000) +
                      " s ahead of this host's clock (at most " + std::to_string(kMaxLearnerClockAheadNs / 1000000000) +
                      " s)");
  }
  if (in_use.incarnation.id == 0) return Status::Ok();
  if (msg.incarnation != in_use.incarnation.id) {
    if (msg.incarnation_started_unix_ns > in_use.incarnation.started_unix_ns) return Status::Ok();  // a restart
    return OutOfRange(v + ": that learner started before the one in use (" + IncarnationName(in_use.incarnation.id) +
                      ")");
  }
  if (msg.version <= in_use.version) {
    return FailedPrecondition(v + ": not newer than the policy in use (" + std::to_string(in_use.version) + ")");
  }
  const double since_s =
      std::max(kMinVersionWindowS, static_cast<double>(later_by(now_unix_ns, in_use.taken_unix_ns)) / 1e9);
  const double ahead = static_cast<double>(msg.version - in_use.version), bound = max_versions_per_s * since_s;
  if (ahead > bound) {
    return OutOfRange(v + ": " + std::to_string(msg.version - in_use.version) + " versions ahead of the one in use (" +
                      std::to_string(in_use.version) + "), more than " + std::to_string(static_cast<uint64_t>(bound)) +
                      " (actor.max_policy_versions_per_s x " + std::to_string(static_cast<int64_t>(since_s)) + " s)");
  }
  return Status::Ok();
}

Status CheckActorStatus(const ActorStatusMsg& s) {
  const std::string who = "actor status of actor " + std::to_string(s.actor_id);
  if (s.schema_version != kSchemaVersion) {
    return InvalidArgument(who + ": schema version " + std::to_string(s.schema_version) + ", expected " +
                           std::to_string(kSchemaVersion));
  }
  if (s.host.size() > kMaxHostLength) {
    return InvalidArgument(who + ": host is " + std::to_string(s.host.size()) + " characters (at most " +
                           std::to_string(kMaxHostLength) + ")");
  }
  for (const char c : s.host) {
    if (c < 0x20 || c > 0x7e) return InvalidArgument(who + ": host has a character that is not printable ASCII");
  }
  for (const auto& [field, count] : {std::pair{"env_steps", s.env_steps}, std::pair{"episodes", s.episodes}}) {
    if (count > kMaxStatusCount) {
      return InvalidArgument(who + ": " + field + " = " + std::to_string(count) + " is more than 2^53");
    }
  }
  struct Bound {
    const char* field;
    double value, low, high;
  };
  constexpr double kAny = 1e12;
  const Bound bounds[] = {
      {"steps_per_second", s.steps_per_second, 0, kAny},
      {"success_rate", s.success_rate, 0, 1},
      {"spl", s.spl, 0, 1},
      {"extra_distance", s.extra_distance, -kAny, kAny},
      {"average_speed", s.average_speed, 0, kAny},
      {"episode_return", s.episode_return, -kAny, kAny},
      {"policy_latency_ms", s.policy_latency_ms, -kAny, kAny},  // across hosts: their clock offset
      {"seconds_policy", s.seconds.policy, 0, kAny},
      {"seconds_physics", s.seconds.physics, 0, kAny},
      {"seconds_camera", s.seconds.camera, 0, kAny},
      {"seconds_reward", s.seconds.reward, 0, kAny},
      {"seconds_transport", s.seconds.transport, 0, kAny},
      {"seconds_held_back", s.seconds.held_back, 0, kAny},
      {"seconds_other", s.seconds.other, 0, kAny},
  };
  const auto out_of_bounds = [&who](const std::string& field, double value, double low, double high) {
    char text[160];
    std::snprintf(text, sizeof text, " = %g is not in [%g, %g]", value, low, high);
    return InvalidArgument(who + ": " + field + text);
  };
  for (const Bound& b : bounds) {
    if (!(b.value >= b.low && b.value <= b.high)) return out_of_bounds(b.field, b.value, b.low, b.high);  // NaN fails
  }
  for (int k = 0; k < metrics::kEndingCount; ++k) {
    const double rate = s.ending_rate[k];
    if (!(rate >= 0 && rate <= 1)) return out_of_bounds(metrics::EndingRateKey(metrics::kEndings[k]), rate, 0, 1);
  }
  return Status::Ok();
}

std::string IncarnationName(uint64_t id) {
  char text[24];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(id));
  return text;
}

const char* RejectionName(Rejection r) {
  switch (r) {
    case Rejection::kNone:
      return "none";
    case Rejection::kSchemaVersion:
      return "schema_version";
    case Rejection::kShape:
      return "shape";
    case Rejection::kNonFinite:
      return "non_finite";
    case Rejection::kActionBounds:
      return "action_bounds";
    case Rejection::kOversized:
      return "oversized";
    case Rejection::kOutOfBounds:
      return "out_of_bounds";
    case Rejection::kIdentity:
      return "identity";
  }
  return "unknown";
}

Rejection CheckTransitions(const TransitionBatchMsg& b, const BatchExpectation& e) {
  if (b.writer_partition != ActorPartition(b.actor_id)) return Rejection::kIdentity;
  if (b.schema_version != kSchemaVersion) return Rejection::kSchemaVersion;
  if (b.steps.size() > e.max_steps) return Rejection::kOversized;
  const obs::ObservationSpec& o = e.observation;
  if (b.height != o.height || b.width != o.width || b.depth_bits != o.depth_bits) return Rejection::kShape;
  const std::size_t frame_bytes = o.FrameBytes();
  for (const UavStepMsg& s : b.steps) {
    if (s.uav >= e.num_uavs) return Rejection::kShape;  // a replay stream of a UAV no actor flies
    if (s.next_frame.size() != frame_bytes) return Rejection::kShape;
    if (s.episode_start && s.first_frame.size() != frame_bytes) return Rejection::kShape;
    if (!Finite(s.action) || !Finite(s.next_vec) || !std::isfinite(s.reward) ||
        (s.episode_start && !Finite(s.first_vec))) {
      return Rejection::kNonFinite;
    }
    for (float a : s.action) {
      if (a < -1.0f || a > 1.0f) return Rejection::kActionBounds;
    }
    if (!WithinBounds(s.next_vec, e.bounds) || (s.episode_start && !WithinBounds(s.first_vec, e.bounds)) ||
        std::abs(s.reward) > e.bounds.max_abs_reward) {
      return Rejection::kOutOfBounds;
    }
  }
  return Rejection::kNone;
}

}  // namespace cfsnav::dds
