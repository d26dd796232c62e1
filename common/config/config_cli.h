// The process edge shared by every cfsnav binary: the common flags (--config, --set,
// --print-config, --log-level, --log-file, --help), loading + overriding + validating the
// config, logging set-up, and turning a final Status into an exit code. One-line errors go to
// stderr; bad input (flags, config) exits 2, any other failure exits 1.
// Used from main() only.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/util/flags.h"
#include "common/util/status.h"
#include "config.pb.h"

namespace cfsnav {

inline constexpr int kExitBadInput = 2;
inline constexpr int kExitFailure = 1;

struct CommonFlags {
  std::string config_path;
  std::vector<std::string> overrides;  // --set path=value, in order
  bool print_config = false;
  std::string log_level;  // empty: the config's logging.level
  std::string log_file;   // empty: the config's logging.file
};

// kLoggingOnly: a binary that takes no config of its own (cfsnav-study: each method names its
// config in the study file) has only --log-level and --log-file, so that --help lists no flag
// it would ignore and an unknown --config or --set is refused.
enum class CommonFlagSet { kConfigAndLogging, kLoggingOnly };
void AddCommonFlags(FlagParser* parser, CommonFlags* flags, CommonFlagSet set = CommonFlagSet::kConfigAndLogging);

// Where a binary's config comes from before the overrides; the default loads --config.
using ConfigSource = std::function<Expected<config::Config>()>;

// Loads the base config (flags.config_path, or `source` when given), applies the overrides and
// --log-level/--log-file, then validates.
Expected<config::Config> ResolveConfig(const CommonFlags& flags, const ConfigSource& source = nullptr);

// 0 for OK, kExitBadInput for InvalidArgument/NotFound/FailedPrecondition (bad input: rerunning
// will not help), kExitFailure otherwise.
int ExitCodeFor(const Status& status);

struct MainSpec {
  std::string role;  // logging role: "learner", "actor", ...
  FlagParser* parser = nullptr;
  CommonFlags* common = nullptr;
  // Evaluated after flag parsing, for the log prefix (actors only).
  std::function<std::optional<int>()> actor_id;
  std::function<Status(const config::Config&)> run;
  ConfigSource source = nullptr;  // default: the --config file
};

// Parses flags, handles --help and --print-config, resolves the config, starts logging, runs
// spec.run and returns the process exit code. Exceptions escaping run are caught here.
int RunMain(const MainSpec& spec, int argc, const char* const* argv);

}  // namespace cfsnav
