// The local cluster's supervision policy as a state machine, without processes of its own: the
// launcher (deploy/local_cluster.h) tells it what happened (a process exited, a stop was asked
// for) and performs what Step(now) returns (start, SIGTERM, SIGKILL); tests drive it with a
// clock of their own.
//
//   process 0 is the primary (the learner); the others are secondaries (the actors)
//   running --exit 0--> done                 (the primary done: the run stops, "learner finished")
//           --exit 2--> failed, not restarted (it refused its input)
//           --crash---> waiting restart_backoff * 2^(crashes - 1) (at most 2^5), then started again;
//                       more than max_restarts crashes: failed, given up
//   stop (signal, duration, primary done): SIGTERM to the secondaries first, so that their last
//       batches reach the primary; SIGTERM to the primary once they are gone; SIGKILL to whatever
//       still runs stop_timeout after the stop began (failed). Nothing restarts while stopping.
//   over: every process has ended after a stop, or none is left to run.
//
// Not thread-safe: one thread (the launcher's) calls it.
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "common/util/subprocess.h"

namespace cfsnav::deploy {

struct SupervisorOptions {
  int max_restarts = 5;
  std::chrono::milliseconds restart_backoff{500};
  std::chrono::milliseconds stop_timeout{20000};
};

struct SupervisorAction {
  enum Kind { kStart, kTerminate, kKill };
  Kind kind;
  int process;
  bool operator==(const SupervisorAction&) const = default;
};

class Supervisor {
 public:
  using Clock = std::chrono::steady_clock;
  // `names` of the processes, the primary first; all start at the first Step.
  Supervisor(std::vector<std::string> names, SupervisorOptions options);

  // Process `process` exited (reaped) at `now`.
  void OnExit(int process, const ExitStatus& exit, Clock::time_point now);
  // A start the launcher could not make counts as a crash.
  void OnStartFailed(int process, Clock::time_point now);
  // Stops the run (the first call counts); `reason` is said in the log line.
  void RequestStop(const std::string& reason, Clock::time_point now);
  // What to do now; call after every OnExit and periodically.
  std::vector<SupervisorAction> Step(Clock::time_point now);

  bool stopping() const { return stop_began_.has_value(); }
  bool over() const;
  bool failed() const;  // a process failed for good
  int running() const;  // started and not yet exited
  // Lines for the launcher's log since the last call ("actor-1 ended (exit 1); restarting in 500 ms").
  std::vector<std::string> TakeLog();

 private:
  enum class State { kNotStarted, kRunning, kWaitingRestart, kDone };
  struct Process {
    std::string name;
    State state = State::kNotStarted;
    int crashes = 0;
    Clock::time_point restart_at{};
    bool terminated = false;  // SIGTERM sent during the stop
    bool failed = false;
  };
  void Crashed(Process* p, const std::string& why, Clock::time_point now);

  std::vector<Process> processes_;
  SupervisorOptions options_;
  std::optional<Clock::time_point> stop_began_;
  bool killed_ = false;
  std::vector<std::string> log_;
};

}  // namespace cfsnav::deploy
