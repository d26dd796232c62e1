// What an exported policy says about itself, one list of key/value strings that both export
// formats carry (the ONNX model's metadata_props, the raw file's "metadata" object): the
// training config (secrets redacted), the update count, the source checkpoint and its CRC, the
// camera model, the action's meaning and limits, the CFS masks' open fraction and the training
// precision. The keys are listed in README ("Flying a trained policy"). Pure; thread-compatible.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/policy/gaussian_actor.h"
#include "flight/policy_runtime.h"

namespace cfsnav::flight {

using Metadata = std::vector<std::pair<std::string, std::string>>;

// The keys a loader reads back (raw_policy_file.h): the rest is for people and other tools.
inline constexpr const char* kConfigKey = "cfsnav.config";            // text format
inline constexpr const char* kUpdatesKey = "cfsnav.updates";          // decimal
inline constexpr const char* kFingerprintKey = "cfsnav.fingerprint";  // 16 hex digits
inline constexpr const char* kSourceCrcKey = "cfsnav.source_crc32";   // 8 hex digits

Metadata ExportMetadata(const PolicyRuntime& runtime);
// The fraction of the CFS modules' channels whose deterministic mask is above zero, over every
// module together; nullopt for SAC+RAE (no module).
std::optional<double> MaskOpenFraction(const policy::CfsMasks& masks);

}  // namespace cfsnav::flight
