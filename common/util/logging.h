// Process-wide logging on spdlog. Every line carries the process role and, for actors, the actor
// id, so interleaved output from a local cluster stays readable:
//   2026-12-14 23:59:01.123 [actor-3] [info] episode 12: success 0.75
// InitLogging() is called once from main() before any thread starts; after that the spdlog
// default logger is thread-safe and modules simply call spdlog::info(...) and friends.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include <spdlog/common.h>

#include "common/util/status.h"

namespace cfsnav {

struct LogOptions {
  std::string role;             // "learner", "actor", "launch", "eval", ...
  std::optional<int> actor_id;  // appended to the role as "actor-3"
  std::string level = "info";   // trace | debug | info | warn | error | critical | off
  std::string file;             // also write to this file when not empty (appended)
};

// Parses a --log-level value; the error names the flag and the bad value.
Expected<spdlog::level::level_enum> ParseLogLevel(const std::string& name);

// Replaces the default logger with one writing to stderr (and the file, if given).
Status InitLogging(const LogOptions& options);

// At most one log line per `period` for an event that can repeat at a high rate (a refused
// message from a flooding sender): the first is logged at once, later ones when `period` has
// passed since the last logged one, saying how many were held back. Thread-compatible.
class LogLimiter {
 public:
  explicit LogLimiter(std::chrono::steady_clock::duration period) : period_(period) {}
  // True: log this event now; *held_back is the number not logged since the last logged one.
  bool Allow(std::chrono::steady_clock::time_point now, int64_t* held_back);
  // What a logged refusal adds for `held_back`: "" for none, else " (N more refused since the last
  // such line)".
  static std::string HeldBackNote(int64_t held_back);

 private:
  std::chrono::steady_clock::duration period_;
  std::optional<std::chrono::steady_clock::time_point> last_logged_;
  int64_t held_back_ = 0;
};

}  // namespace cfsnav
