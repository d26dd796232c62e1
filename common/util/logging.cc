#include "common/util/logging.h"

#include <memory>
#include <vector>

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

namespace cfsnav {

Expected<spdlog::level::level_enum> ParseLogLevel(const std::string& name) {
  static constexpr const char* kNames[] = {"trace", "debug", "info", "warn", "error", "critical", "off"};
  for (int i = 0; i < static_cast<int>(std::size(kNames)); ++i) {
    if (name == kNames[i]) return static_cast<spdlog::level::level_enum>(i);
  }
  return InvalidArgument("--log-level = \"" + name +
                         "\": must be one of trace, debug, info, warn, error, critical, off");
}

Status InitLogging(const LogOptions& options) {
  CFSNAV_ASSIGN_OR_RETURN(const auto level, ParseLogLevel(options.level));
  std::vector<spdlog::sink_ptr> sinks;
  sinks.push_back(std::make_shared<spdlog::sinks::stderr_color_sink_mt>());
  if (!options.file.empty()) {
    try {
      sinks.push_back(std::make_shared<spdlog::sinks::basic_file_sink_mt>(options.file, false));
    } catch (const spdlog::spdlog_ex& e) {
      return InvalidArgument("--log-file = \"" + options.file + "\": " + e.what());
    }
  }
  std::string name = options.role;
  if (options.actor_id)
    name.append("-").append(std::to_string(*options.actor_id));  // not "-" + string&&: GCC -Wrestrict
  auto logger = std::make_shared<spdlog::logger>(name, sinks.begin(), sinks.end());
  logger->set_pattern("%Y-%m-%d %H:%M:%S.%e [%n] [%l] %v");
  logger->set_level(level);
  logger->flush_on(spdlog::level::warn);
  spdlog::set_default_logger(std::move(logger));
  return Status::Ok();
}

bool LogLimiter::Allow(std::chrono::steady_clock::time_point now, int64_t* held_back) {
  if (last_logged_ && now - *last_logged_ < period_) {
    ++held_back_;
    return false;
  }
  *held_back = held_back_;
  held_back_ = 0;
  last_logged_ = now;
  return true;
}

std::string LogLimiter::HeldBackNote(int64_t held_back) {
  return held_back > 0 ? " (" + std::to_string(held_back) + " more refused since the last such line)" : "";
}

}  // namespace cfsnav
