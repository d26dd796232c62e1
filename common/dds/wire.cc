#include "common/dds/wire.h"

#include <chrono>
#include <cmath>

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

}  // namespace

PolicyMsg PackPolicy(uint64_t version, uint64_t learner_step, uint64_t fingerprint, std::span<const float> data) {
  const uint32_t crc = Crc32Of<float>(data);
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  return {kSchemaVersion,
          version,
          learner_step,
          fingerprint,
          crc,
          data,
          std::chrono::duration_cast<std::chrono::nanoseconds>(now).count()};
}

Status CheckPolicy(const PolicyMsg& msg, uint64_t fingerprint, std::size_t size, uint64_t newer_than) {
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
  if (msg.version <= newer_than) {
    return FailedPrecondition(v + ": not newer than the policy in use (" + std::to_string(newer_than) + ")");
  }
  return Status::Ok();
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
  }
  return "unknown";
}

Rejection CheckTransitions(const TransitionBatchMsg& b, const BatchExpectation& e) {
  if (b.schema_version != kSchemaVersion) return Rejection::kSchemaVersion;
  if (b.steps.size() > e.max_steps) return Rejection::kOversized;
  const obs::ObservationSpec& o = e.observation;
  if (b.height != o.height || b.width != o.width || b.depth_bits != o.depth_bits) return Rejection::kShape;
  const std::size_t frame_bytes = o.FrameBytes();
  for (const UavStepMsg& s : b.steps) {
    if (s.next_frame.size() != frame_bytes) return Rejection::kShape;
    if (s.episode_start && s.first_frame.size() != frame_bytes) return Rejection::kShape;
    if (!Finite(s.action) || !Finite(s.next_vec) || !std::isfinite(s.reward) ||
        (s.episode_start && !Finite(s.first_vec))) {
      return Rejection::kNonFinite;
    }
    for (float a : s.action) {
      if (a < -1.0f || a > 1.0f) return Rejection::kActionBounds;
    }
  }
  return Rejection::kNone;
}

}  // namespace cfsnav::dds
