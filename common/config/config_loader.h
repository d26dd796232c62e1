// Reading a configuration from protobuf text format. Every error is one line naming the source,
// line and column (1-based) and what was wrong there, e.g.
//   configs/x.pbtxt:12:5: unknown field "num_uav" in EnvConfig
// Loading does not validate ranges: Validate() (config_validate.h) does, after overrides.
// A config file may name a `base` (idl/config.proto, Config.base): LoadConfigFile reads the
// chain of bases and lays each file over the one below (OverlayConfig); a missing base, a
// cycle or a chain deeper than kMaxConfigBases is one error line naming the files.
// Pure functions; thread-safe.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "common/util/status.h"
#include "config.pb.h"

namespace cfsnav {

// `source` names the text in error messages (a path, "<--set>", ...).
Expected<config::Config> ParseConfigText(std::string_view text, std::string_view source);

// The file with its bases resolved: the result's `base` is empty.
inline constexpr int kMaxConfigBases = 16;
Expected<config::Config> LoadConfigFile(const std::string& path);
// `over` laid over `*base`: each field `over` sets replaces the base's (a message field by
// field, a repeated field's list whole).
void OverlayConfig(const config::Config& over, config::Config* base);

// The same for any message type in text format (evaluation suites, ...).
Status ParseTextProto(std::string_view text, std::string_view source, google::protobuf::Message* out);
// `what` names the file's kind in the error for a missing file ("config file", "suite"). A
// file that is not a regular one (a device, a pipe) or is over kMaxTextProtoBytes is refused.
inline constexpr std::uintmax_t kMaxTextProtoBytes = 16u << 20;
Status LoadTextProtoFile(const std::string& path, const std::string& what, google::protobuf::Message* out);

}  // namespace cfsnav
