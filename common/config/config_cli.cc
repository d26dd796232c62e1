#include "common/config/config_cli.h"

#include <exception>
#include <iostream>

#include <spdlog/spdlog.h>

#include "common/config/config_loader.h"
#include "common/config/config_override.h"
#include "common/config/config_text.h"
#include "common/config/config_validate.h"
#include "common/util/logging.h"
#include "common/util/memory.h"

namespace cfsnav {

void AddCommonFlags(FlagParser* parser, CommonFlags* flags, CommonFlagSet set) {
  if (set == CommonFlagSet::kConfigAndLogging) {
    parser->AddString("config", &flags->config_path, "configuration file (protobuf text format)");
    parser->AddRepeated("set", &flags->overrides, "override a config field: path.to.field=value");
    parser->AddBool("print-config", &flags->print_config, "print the effective config and exit");
  }
  parser->AddString("log-level", &flags->log_level, "trace|debug|info|warn|error|critical|off");
  parser->AddString("log-file", &flags->log_file, "also append log lines to this file");
}

Expected<config::Config> ResolveConfig(const CommonFlags& flags, const ConfigSource& source) {
  if (!source && flags.config_path.empty()) return InvalidArgument("--config is required (see --help)");
  CFSNAV_ASSIGN_OR_RETURN(config::Config cfg, source ? source() : LoadConfigFile(flags.config_path));
  CFSNAV_RETURN_IF_ERROR(ApplyOverrides(flags.overrides, &cfg));
  if (!flags.log_level.empty()) {
    CFSNAV_RETURN_IF_ERROR(ParseLogLevel(flags.log_level).status());
    cfg.mutable_logging()->set_level(flags.log_level);
  }
  if (!flags.log_file.empty()) cfg.mutable_logging()->set_file(flags.log_file);
  CFSNAV_RETURN_IF_ERROR(Validate(cfg));
  return cfg;
}

int ExitCodeFor(const Status& status) {
  if (status.ok()) return 0;
  // Rerunning will not help: the input is wrong, or (kFailedPrecondition) so is the state it
  // asks for, e.g. a run directory another learner holds.
  const bool bad_input = status.code() == StatusCode::kInvalidArgument || status.code() == StatusCode::kNotFound ||
                         status.code() == StatusCode::kFailedPrecondition;
  return bad_input ? kExitBadInput : kExitFailure;
}

int RunMain(const MainSpec& spec, int argc, const char* const* argv) {
  KeepFreedMemory();
  if (Status s = spec.parser->Parse(argc, argv); !s.ok()) {
    std::cerr << s.message() << "\n";
    return kExitBadInput;
  }
  if (spec.parser->help_requested()) {
    std::cout << spec.parser->Usage();
    return 0;
  }
  auto cfg = ResolveConfig(*spec.common, spec.source);
  if (!cfg.ok()) {
    std::cerr << cfg.status().message() << "\n";
    return ExitCodeFor(cfg.status());
  }
  if (spec.common->print_config) {
    std::cout << EffectiveConfigText(*cfg);
    return 0;
  }
  LogOptions log{spec.role, spec.actor_id ? spec.actor_id() : std::nullopt, cfg->logging().level(),
                 cfg->logging().file()};
  if (Status s = InitLogging(log); !s.ok()) {
    std::cerr << s.message() << "\n";
    return kExitBadInput;
  }
  Status result;
  try {
    result = spec.run(*cfg);
  } catch (const std::exception& e) {
    result = Internal(std::string("uncaught exception: ") + e.what());
  }
  if (!result.ok()) {
    spdlog::error("{}", result.message());
    spdlog::default_logger()->flush();
  }
  return ExitCodeFor(result);
}

}  // namespace cfsnav
