// The raw policy file (cfsnav-export --format raw): a flat float32 file with a JSON header, for
// programs without protobuf or ONNX (a microcontroller's loader). The one owner of the format;
// PolicyRuntime::Open reads it. Little-endian throughout:
//   bytes 0-7     "CFSNVRAW"
//   bytes 8-11    uint32 H: the header's length
//   H bytes       the JSON header (UTF-8), then zeros up to a multiple of 4 bytes
//   4 V bytes     V float32 values: the policy's parameters in broadcast order (policy.h)
//   4 bytes       uint32 CRC-32 (IEEE) of every byte before it
// The header: {"format": "cfsnav-policy-raw", "version": 1, "metadata": {ExportMetadata(), whose
// config, update count, fingerprint and source CRC a loader reads back (policy_metadata.h's
// keys)}, "values": V, "tensors": [{"name", "rows", "cols", "offset"}]}.
// Each tensor is row-major at `offset` values into the data; their layouts are the layers' own
// (README, "Flying a trained policy"). Pure functions; thread-safe.
#pragma once

#include <string>
#include <string_view>

#include "common/checkpoint/checkpoint_policy.h"
#include "common/util/status.h"
#include "flight/policy_runtime.h"

namespace cfsnav::flight {

std::string RawPolicyBytes(PolicyRuntime& runtime);
bool IsRawPolicyFile(std::string_view bytes);
// kInvalidArgument naming `name` and the first thing wrong: the magic, a length, the header's
// JSON or one of its fields or metadata keys (named), the CRC, a non-finite value, tensors that do
// not tile the data.
Expected<checkpoint::CheckpointPolicy> ParseRawPolicy(std::string_view bytes, const std::string& name);

}  // namespace cfsnav::flight
