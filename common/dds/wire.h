// What crosses the wire, checked before it is used: a received sample is validated here, in
// the module that owns the DDS types, and anything that fails is refused with its reason (the
// learner counts reasons; actors log and keep their old policy). Nothing from the network can
// crash the process: every length is checked against the declared shape before any access.
// Pure functions; thread-safe.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "common/util/status.h"
#include "policy.h"
#include "transitions.h"

namespace cfsnav::dds {

inline constexpr uint32_t kSchemaVersion = 1;

// ---- policy parameters (learner -> actors)

// Fills msg around `data` (borrowed: it must outlive the write) with the CRC of its bytes.
void PackPolicy(uint64_t version, uint64_t learner_step, uint64_t fingerprint, std::span<const float> data,
                cfsnav_msg_PolicyParameters* msg);

// Refuses a wrong schema version, an architecture fingerprint other than `fingerprint`, a size
// other than `size`, a CRC mismatch, and a version not newer than `newer_than`.
Status CheckPolicy(const cfsnav_msg_PolicyParameters& msg, uint64_t fingerprint, std::size_t size, uint64_t newer_than);

// ---- transition batches (actors -> learner)

enum class Rejection {
  kNone = 0,
  kSchemaVersion,
  kShape,         // image size or depth bits other than the learner's, frame or step lengths
  kNonFinite,     // NaN or infinity in a vector, action or reward
  kActionBounds,  // an action outside [-1, 1]
  kOversized,     // more steps than any actor sends
};
inline constexpr int kRejectionKinds = 6;
const char* RejectionName(Rejection r);

struct BatchExpectation {
  uint16_t height = 84, width = 84;
  uint8_t depth_bits = 8;
  uint32_t max_steps = 64 * 10000;
};

Rejection CheckTransitions(const cfsnav_msg_TransitionBatch& batch, const BatchExpectation& expect);

// A frame of the wire (8-bit values, or 16-bit little endian) as integers.
void DecodeFrame(const dds_sequence_octet& frame, uint8_t depth_bits, std::vector<uint16_t>* out);

}  // namespace cfsnav::dds
