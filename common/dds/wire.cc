#include "common/dds/wire.h"

#include <cmath>

#include "common/util/crc32.h"

namespace cfsnav::dds {
namespace {

bool Finite(const float* v, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

}  // namespace

void PackPolicy(uint64_t version, uint64_t learner_step, uint64_t fingerprint, std::span<const float> data,
                cfsnav_msg_PolicyParameters* msg) {
  *msg = cfsnav_msg_PolicyParameters{};
  msg->schema_version = kSchemaVersion;
  msg->version = version;
  msg->learner_step = learner_step;
  msg->fingerprint = fingerprint;
  msg->crc32 = Crc32Of<float>(data);
  msg->data._length = msg->data._maximum = static_cast<uint32_t>(data.size());
  msg->data._buffer = const_cast<float*>(data.data());  // borrowed for the write; Cyclone does not modify it
  msg->data._release = false;
}

Status CheckPolicy(const cfsnav_msg_PolicyParameters& msg, uint64_t fingerprint, std::size_t size, uint64_t newer_than) {
  const std::string v = "policy version " + std::to_string(msg.version);
  if (msg.schema_version != kSchemaVersion) {
    return InvalidArgument(v + ": schema version " + std::to_string(msg.schema_version) + ", expected " +
                           std::to_string(kSchemaVersion));
  }
  if (msg.fingerprint != fingerprint) {
    return InvalidArgument(v + ": architecture fingerprint " + std::to_string(msg.fingerprint) + " is not this network's " +
                           std::to_string(fingerprint) + " (learner and actor configs differ)");
  }
  if (msg.data._length != size || (size > 0 && msg.data._buffer == nullptr)) {
    return InvalidArgument(v + ": " + std::to_string(msg.data._length) + " parameters, expected " + std::to_string(size));
  }
  if (Crc32Of<float>(std::span<const float>(msg.data._buffer, msg.data._length)) != msg.crc32) {
    return DataLoss(v + ": CRC mismatch");
  }
  if (msg.version <= newer_than) {
    return FailedPrecondition(v + ": not newer than the policy in use (" + std::to_string(newer_than) + ")");
  }
  return Status::Ok();
}

const char* RejectionName(Rejection r) {
  switch (r) {
    case Rejection::kNone: return "none";
    case Rejection::kSchemaVersion: return "schema_version";
    case Rejection::kShape: return "shape";
    case Rejection::kNonFinite: return "non_finite";
    case Rejection::kActionBounds: return "action_bounds";
    case Rejection::kOversized: return "oversized";
  }
  return "unknown";
}

Rejection CheckTransitions(const cfsnav_msg_TransitionBatch& b, const BatchExpectation& e) {
  if (b.schema_version != kSchemaVersion) return Rejection::kSchemaVersion;
  if (b.steps._length > e.max_steps) return Rejection::kOversized;
  if (b.height != e.height || b.width != e.width || b.depth_bits != e.depth_bits) return Rejection::kShape;
  if (b.steps._length > 0 && b.steps._buffer == nullptr) return Rejection::kShape;
  const uint32_t frame_bytes = static_cast<uint32_t>(b.height) * b.width * (b.depth_bits == 16 ? 2u : 1u);
  for (uint32_t i = 0; i < b.steps._length; ++i) {
    const cfsnav_msg_UavStep& s = b.steps._buffer[i];
    if (s.next_frame._length != frame_bytes || s.next_frame._buffer == nullptr) return Rejection::kShape;
    if (s.episode_start && (s.first_frame._length != frame_bytes || s.first_frame._buffer == nullptr)) {
      return Rejection::kShape;
    }
    if (!Finite(s.action, 3) || !Finite(s.next_vec, 6) || !Finite(&s.reward, 1) ||
        (s.episode_start && !Finite(s.first_vec, 6))) {
      return Rejection::kNonFinite;
    }
    for (float a : s.action) {
      if (a < -1.0f || a > 1.0f) return Rejection::kActionBounds;
    }
  }
  return Rejection::kNone;
}

void DecodeFrame(const dds_sequence_octet& frame, uint8_t depth_bits, std::vector<uint16_t>* out) {
  if (depth_bits == 16) {
    out->resize(frame._length / 2);
    for (std::size_t i = 0; i < out->size(); ++i) {
      (*out)[i] = static_cast<uint16_t>(frame._buffer[2 * i] | (frame._buffer[2 * i + 1] << 8));
    }
    return;
  }
  out->assign(frame._buffer, frame._buffer + frame._length);
}

}  // namespace cfsnav::dds
