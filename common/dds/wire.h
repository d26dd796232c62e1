// What crosses the wire, checked before it is used: the actor checks every policy it receives
// and keeps its old one when a check fails; the learner checks every transition batch and
// counts refusals by reason. Nothing from the network can crash a process: lengths are checked
// against the declared shape before any access. On the plain messages of messages.h, so that
// fuzzers and tests need no DDS. Pure functions; thread-safe.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "common/dds/messages.h"
#include "common/obs/observation_spec.h"
#include "common/obs/transition_bounds.h"
#include "common/util/status.h"

namespace cfsnav::dds {

// One life of a learner. A restarted learner resumes its version count from its checkpoint,
// below what actors last saw; the incarnation tells them it is a new learner, not a stale one.
struct LearnerIncarnation {
  uint64_t id = 0;                   // random, never 0; 0: none
  int64_t started_unix_ns = 0;       // the learner's wall clock at its start: of two, the later wins
  static LearnerIncarnation Draw();  // a fresh id, started now
};

// A policy message of `incarnation` around `data` (borrowed), with the CRC of its bytes,
// stamped with the wall clock now (publish it at once).
PolicyMsg PackPolicy(const LearnerIncarnation& incarnation, uint64_t version, uint64_t learner_step,
                     uint64_t fingerprint, std::span<const float> data);

// What a policy carries: refuses a wrong schema version, an architecture fingerprint other than
// `fingerprint`, a size other than `size`, a CRC mismatch (kDataLoss), a parameter that is not
// finite.
Status CheckPolicy(const PolicyMsg& msg, uint64_t fingerprint, std::size_t size);

// The policy an actor acts with.
struct PolicyInUse {
  LearnerIncarnation incarnation;  // id 0: none yet (random actions)
  uint64_t version = 0;
  int64_t taken_unix_ns = 0;  // the actor's wall clock when it took it
};

// A learner's start may be this far ahead of the actor's clock (hosts' clock offsets); one
// further ahead is refused, or a forged start time would win over every restart to come.
inline constexpr int64_t kMaxLearnerClockAheadNs = int64_t{300} * 1000000000;
// The version bound is never narrower than this many seconds' worth of max_versions_per_s.
inline constexpr double kMinVersionWindowS = 10;

// Whether `msg` is to replace `in_use`, at `now_unix_ns` on the actor's clock. OK: nothing in
// use; a newer version of the same incarnation, at most max_versions_per_s x max(10 s, seconds
// since in_use was taken) ahead; or a learner started later than in_use's, at any version.
// kFailedPrecondition: a version of the same incarnation not newer than in_use (a repeat: the
// normal case of keep-last-1 re-delivery). kOutOfRange: a version too far ahead, a learner
// started earlier than in_use's (another, older learner on the domain), or one whose start is
// more than kMaxLearnerClockAheadNs ahead of now. Called before CheckPolicy: it reads no data.
Status CheckPolicySuccession(const PolicyMsg& msg, const PolicyInUse& in_use, double max_versions_per_s,
                             int64_t now_unix_ns);
// What an actor's status may say before the learner's telemetry keeps it: the schema version,
// a host name of at most kMaxHostLength printable ASCII characters, counts up to
// kMaxStatusCount, and every number finite and in its range (fractions in [0, 1], rates and
// speeds not negative). The error names the
// field and the value.
inline constexpr std::size_t kMaxHostLength = 253;
// env_steps and episodes: no actor counts past 2^53 (exact in a double, as metrics carry them).
inline constexpr uint64_t kMaxStatusCount = uint64_t{1} << 53;
Status CheckActorStatus(const ActorStatusMsg& status);

// An incarnation id as logs and status pages write it: 16 hex digits.
std::string IncarnationName(uint64_t id);
// The wall clock now, in nanoseconds since the Unix epoch.
int64_t UnixNanosNow();

enum class Rejection {
  kNone = 0,
  kSchemaVersion,
  kShape,         // image size or depth bits other than the learner's, frame lengths, a UAV
                  // index beyond the swarm
  kNonFinite,     // NaN or infinity in a vector, action or reward
  kActionBounds,  // an action outside [-1, 1]
  kOversized,     // more steps than any actor sends
  kOutOfBounds,   // a reward, goal distance or velocity beyond obs::TransitionBounds
  kIdentity,      // an actor_id other than its writer's (ActorPartition, topics.h)
};
inline constexpr int kRejectionKinds = 8;
const char* RejectionName(Rejection r);

struct BatchExpectation {
  obs::ObservationSpec observation;  // the frames' shape and encoding a batch must declare
  uint32_t max_steps = 64 * 10000;
  uint32_t num_uavs = 0;         // env.num_uavs: every step's `uav` is below it
  obs::TransitionBounds bounds;  // from the config (all 0 until set: only zeros pass)
};

// First the writer's identity (its partition is ActorPartition(actor_id)), then the schema
// and everything else.
Rejection CheckTransitions(const TransitionBatchMsg& batch, const BatchExpectation& expect);

}  // namespace cfsnav::dds
