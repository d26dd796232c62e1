#include "flight/policy_metadata.h"

#include <cinttypes>
#include <cstdio>

#include "common/config/config_text.h"
#include "common/policy/policy.h"

namespace cfsnav::flight {
namespace {

std::string Hex(uint64_t v, int digits) {
  char text[24];
  std::snprintf(text, sizeof(text), "%0*" PRIx64, digits, v);
  return text;
}

std::string Number(double v) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.9g", v);
  return text;
}

}  // namespace

std::optional<double> MaskOpenFraction(const policy::CfsMasks& masks) {
  int channels = 0, open = 0;
  for (const std::vector<float>* m : {&masks.latent, &masks.input, &masks.hidden1, &masks.hidden2}) {
    channels += static_cast<int>(m->size());
    for (float v : *m) open += v > 0.0f ? 1 : 0;
  }
  if (channels == 0) return std::nullopt;
  return static_cast<double>(open) / channels;
}

Metadata ExportMetadata(const PolicyRuntime& r) {
  const checkpoint::CheckpointPolicy& s = r.source();
  const ObservationShape shape = r.shape();
  const obs::UavLimits& l = r.limits();
  Metadata m = {
      {"cfsnav.export_version", "1"},
      {"cfsnav.source_checkpoint", s.source},
      {kSourceCrcKey, Hex(s.crc32, 8)},
      {kUpdatesKey, std::to_string(s.updates)},
      {kFingerprintKey, Hex(s.fingerprint, 16)},
      {"cfsnav.trained_precision", config::Precision_Name(s.config.sac().precision())},
      {"cfsnav.camera.frames", std::to_string(shape.frames)},
      {"cfsnav.camera.height", std::to_string(shape.height)},
      {"cfsnav.camera.width", std::to_string(shape.width)},
      {"cfsnav.camera.horizontal_fov_deg", Number(shape.horizontal_fov_deg)},
      {"cfsnav.camera.min_range_m", Number(shape.min_range)},
      {"cfsnav.camera.max_range_m", Number(shape.max_range)},
      {"cfsnav.body_frame", "x forward, y left, z up (FLU)"},
      {"cfsnav.action_mode", l.lateral ? "LATERAL" : "YAW_RATE"},
      {"cfsnav.command",
       l.lateral ? "forward m/s, climb m/s, lateral m/s (+ left)" : "forward m/s, climb m/s, yaw rate rad/s (+ left)"},
      {"cfsnav.limits.min_forward_mps", Number(l.min_forward)},
      {"cfsnav.limits.max_forward_mps", Number(l.max_forward)},
      {"cfsnav.limits.max_climb_mps", Number(l.max_climb)},
      {"cfsnav.limits.max_yaw_rate_radps", Number(l.max_yaw_rate)},
      {"cfsnav.limits.max_lateral_mps", Number(l.max_lateral)},
  };
  const std::optional<double> open = MaskOpenFraction(r.policy().DeterministicMasks());
  m.emplace_back("cfsnav.cfs", open ? "on" : "off (SAC+RAE)");
  if (open) m.emplace_back("cfsnav.cfs.open_fraction", Number(*open));
  m.emplace_back(kConfigKey, EffectiveConfigText(WithSecretsRedacted(s.config)));
  return m;
}

}  // namespace cfsnav::flight
