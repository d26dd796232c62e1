// What the multi-process integration tests and benchmarks share: a temporary directory and a
// DDS domain per test process, starting a project binary or another command as a child with
// its output in a file, waiting for a condition or a child with a time limit, and reading the
// learner's metrics log (through its record, common/metrics). Header-only; for tests only (they
// link cfsnav_metrics).
#pragma once

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "common/metrics/metrics_record.h"
#include "common/util/subprocess.h"

namespace cfsnav::testing {

inline std::string ReadFile(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Starts `argv` as a child (common/util/subprocess.h: argv[0] a path, or a name looked up on
// PATH; a command that cannot start exits 127), stdout and stderr into `log`, `env` set on top
// of this process's environment; it gets SIGTERM if this test process dies. The child only
// execs, so this is safe in a process that has started DDS. Returns the pid (reaped by
// WaitExit), -1 on failure.
// Seconds of the steady clock since `t`.
inline double SecondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

inline pid_t SpawnCommand(const std::vector<std::string>& argv, const std::filesystem::path& log,
                          const std::map<std::string, std::string>& env = {}) {
  auto child = Subprocess::Exec(argv, {.output_file = log.string(), .environment = env, .stop_with_parent = true});
  return child.ok() ? child->Release() : -1;
}

// Starts build/bin/`binary` (CFSNAV_BIN_DIR, defined by the including target) with `args`.
inline pid_t Spawn(const std::string& binary, const std::vector<std::string>& args, const std::filesystem::path& log) {
  std::vector<std::string> argv{std::string(CFSNAV_BIN_DIR) + "/" + binary};
  argv.insert(argv.end(), args.begin(), args.end());
  return SpawnCommand(argv, log);
}

// An empty directory <temp>/<name><pid> of this test process (emptied if it exists).
inline std::filesystem::path FreshTempDir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / (name + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// A DDS domain id in [1, 200] for this test process: tests run side by side (ctest -j) in
// different processes, and a different `salt` per test keeps their domains apart.
inline int TestDomainId(std::size_t salt) {
  return 1 + static_cast<int>((static_cast<std::size_t>(::getpid()) * salt) % 200);
}

inline bool WaitFor(const std::function<bool()>& ok, std::chrono::seconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    if (ok()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return false;
}

// Waits up to `limit` for `pid` to exit; its exit code, or -1 (killed then) when it did not,
// or -2 when a signal ended it.
inline int WaitExit(pid_t pid, std::chrono::seconds limit) {
  std::optional<ExitStatus> exit;
  if (!WaitFor([&] { return (exit = TryReap(pid)).has_value(); }, limit)) {
    ::kill(pid, SIGKILL);
    while (!(exit = TryReap(pid))) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    return -1;
  }
  return exit->signal != 0 ? -2 : exit->code;
}

// A child that is stopped when the test leaves its scope, a failed ASSERT included (a launcher
// left running keeps its whole cluster training beside later tests): SIGTERM, then SIGKILL after
// `grace`. Stop() does it early and returns WaitExit's code; Wait() waits for the child to end
// by itself (WaitExit: killed after `limit`).
class ScopedChild {
 public:
  explicit ScopedChild(pid_t pid, std::chrono::seconds grace = std::chrono::seconds(90)) : pid_(pid), grace_(grace) {}
  ScopedChild(const ScopedChild&) = delete;
  ScopedChild& operator=(const ScopedChild&) = delete;
  ~ScopedChild() {
    if (pid_ > 0) Stop();
  }
  pid_t pid() const { return pid_; }
  int Stop() {
    ::kill(pid_, SIGTERM);
    return Wait(grace_);
  }
  int Wait(std::chrono::seconds limit) {
    const int code = WaitExit(pid_, limit);
    pid_ = -1;
    return code;
  }

 private:
  pid_t pid_;
  std::chrono::seconds grace_;
};

inline void KillMatching(const std::string& pattern) { std::system(("pkill -9 -f -- '" + pattern + "'").c_str()); }

// Processes other than this one whose command line (arguments joined by spaces) contains `text`.
inline std::vector<pid_t> PidsMatching(const std::string& text) {
  std::vector<pid_t> pids;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/proc", ec)) {
    const std::string pid = e.path().filename().string();
    if (pid.find_first_not_of("0123456789") != std::string::npos || pid == std::to_string(::getpid())) continue;
    std::string cmdline = ReadFile(e.path() / "cmdline");
    std::replace(cmdline.begin(), cmdline.end(), '\0', ' ');
    if (cmdline.find(text) != std::string::npos) pids.push_back(static_cast<pid_t>(std::stoi(pid)));
  }
  return pids;
}
inline int CountMatching(const std::string& text) { return static_cast<int>(PidsMatching(text).size()); }

inline std::string LastLine(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line, last;
  while (std::getline(in, line)) last = line;
  return last;
}

// The number right after the first match of `pattern` in `line`, -1 when there is none.
inline double NumberAfter(const std::string& line, const std::string& pattern) {
  std::smatch m;
  return std::regex_search(line, m, std::regex(pattern + "([-0-9.eE+]+)")) ? std::stod(m[1]) : -1;
}

// A top-level value of a metrics line (common/metrics/metrics_record.h), -1 when the line does
// not parse or has none.
inline double Field(const std::string& line, const std::string& key) {
  const auto record = metrics::MetricsRecord::Parse(line);
  return record.ok() ? record->Get(key).value_or(-1) : -1;
}

// A value of actor `id`'s entry in a metrics line's per_actor object, -1 when there is none.
inline double ActorField(const std::string& line, int id, const std::string& key) {
  const auto record = metrics::MetricsRecord::Parse(line);
  return record.ok() ? record->GetActor(static_cast<uint32_t>(id), key).value_or(-1) : -1;
}

}  // namespace cfsnav::testing
