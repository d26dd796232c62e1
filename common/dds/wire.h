// What crosses the wire, checked before it is used: the actor checks every policy it receives
// and keeps its old one when a check fails; the learner checks every transition batch and
// counts refusals by reason. Nothing from the network can crash a process: lengths are checked
// against the declared shape before any access. On the plain messages of messages.h, so that
// fuzzers and tests need no DDS. Pure functions; thread-safe.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "common/dds/messages.h"
#include "common/obs/observation_spec.h"
#include "common/util/status.h"

namespace cfsnav::dds {

// A policy message around `data` (borrowed), with the CRC of its bytes, stamped with the wall
// clock now (publish it at once).
PolicyMsg PackPolicy(uint64_t version, uint64_t learner_step, uint64_t fingerprint, std::span<const float> data);

// Refuses a wrong schema version, an architecture fingerprint other than `fingerprint`, a size
// other than `size`, a CRC mismatch (kDataLoss), a parameter that is not finite, and a version
// not newer than `newer_than` (kFailedPrecondition).
Status CheckPolicy(const PolicyMsg& msg, uint64_t fingerprint, std::size_t size, uint64_t newer_than);

enum class Rejection {
  kNone = 0,
  kSchemaVersion,
  kShape,         // image size or depth bits other than the learner's, frame lengths
  kNonFinite,     // NaN or infinity in a vector, action or reward
  kActionBounds,  // an action outside [-1, 1]
  kOversized,     // more steps than any actor sends
};
inline constexpr int kRejectionKinds = 6;
const char* RejectionName(Rejection r);

struct BatchExpectation {
  obs::ObservationSpec observation;  // the frames' shape and encoding a batch must declare
  uint32_t max_steps = 64 * 10000;
};

Rejection CheckTransitions(const TransitionBatchMsg& batch, const BatchExpectation& expect);

}  // namespace cfsnav::dds
