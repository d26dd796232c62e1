#include "deploy/supervisor.h"

#include <signal.h>

#include <algorithm>

#include "common/config/config_cli.h"

namespace cfsnav::deploy {

Supervisor::Supervisor(std::vector<std::string> names, SupervisorOptions options) : options_(options) {
  for (std::string& name : names) processes_.push_back({.name = std::move(name)});
}

void Supervisor::OnExit(int process, const ExitStatus& exit, Clock::time_point now) {
  Process& p = processes_[static_cast<std::size_t>(process)];
  if (p.state != State::kRunning) return;
  p.state = State::kDone;
  if (stopping()) {
    // SIGTERM is how a stop ends a process; anything else but a clean exit is a failure.
    p.failed = p.failed || (!exit.clean() && exit.signal != SIGTERM);
    return;
  }
  if (exit.clean()) {
    if (process == 0) RequestStop("learner finished", now);
    return;
  }
  if (exit.signal == 0 && exit.code == kExitBadInput) {
    log_.push_back(p.name + " refused its input (exit 2): not restarting");
    p.failed = true;
  } else {
    Crashed(&p, exit.ToString(), now);
  }
  if (process == 0 && p.state == State::kDone) RequestStop("learner failed", now);
}

void Supervisor::OnStartFailed(int process, Clock::time_point now) {
  Process& p = processes_[static_cast<std::size_t>(process)];
  p.state = State::kDone;
  Crashed(&p, "could not start", now);
  if (process == 0 && p.state == State::kDone) RequestStop("learner failed", now);
}

void Supervisor::Crashed(Process* p, const std::string& why, Clock::time_point now) {
  if (++p->crashes > options_.max_restarts) {
    log_.push_back(p->name + " crashed " + std::to_string(p->crashes) + " times: giving up");
    p->state = State::kDone;
    p->failed = true;
    return;
  }
  const auto backoff = options_.restart_backoff * (1 << std::min(p->crashes - 1, 5));
  log_.push_back(p->name + " ended (" + why + "); restarting in " + std::to_string(backoff.count()) + " ms");
  p->state = State::kWaitingRestart;
  p->restart_at = now + backoff;
}

void Supervisor::RequestStop(const std::string& reason, Clock::time_point now) {
  if (stopping()) return;
  stop_began_ = now;
  log_.push_back("stopping (" + reason + ")");
}

std::vector<SupervisorAction> Supervisor::Step(Clock::time_point now) {
  std::vector<SupervisorAction> actions;
  const int n = static_cast<int>(processes_.size());
  if (!stopping()) {
    for (int i = 0; i < n; ++i) {
      Process& p = processes_[static_cast<std::size_t>(i)];
      if (p.state == State::kNotStarted || (p.state == State::kWaitingRestart && now >= p.restart_at)) {
        p.state = State::kRunning;
        actions.push_back({SupervisorAction::kStart, i});
      }
    }
    return actions;
  }
  for (Process& p : processes_) {
    if (p.state == State::kNotStarted || p.state == State::kWaitingRestart) p.state = State::kDone;
  }
  // Secondaries first; the primary once none of them runs.
  bool secondaries_running = false;
  for (int i = 1; i < n; ++i) {
    Process& p = processes_[static_cast<std::size_t>(i)];
    if (p.state != State::kRunning) continue;
    secondaries_running = true;
    if (!p.terminated) {
      p.terminated = true;
      actions.push_back({SupervisorAction::kTerminate, i});
    }
  }
  Process& primary = processes_[0];
  if (!secondaries_running && primary.state == State::kRunning && !primary.terminated) {
    primary.terminated = true;
    actions.push_back({SupervisorAction::kTerminate, 0});
  }
  if (!killed_ && now >= *stop_began_ + options_.stop_timeout) {
    killed_ = true;
    for (int i = 0; i < n; ++i) {
      Process& p = processes_[static_cast<std::size_t>(i)];
      if (p.state != State::kRunning) continue;
      log_.push_back(p.name + " did not stop in time: SIGKILL");
      p.failed = true;
      actions.push_back({SupervisorAction::kKill, i});
    }
  }
  return actions;
}

bool Supervisor::over() const {
  return stopping() &&
         std::all_of(processes_.begin(), processes_.end(), [](const Process& p) { return p.state == State::kDone; });
}

bool Supervisor::failed() const {
  return std::any_of(processes_.begin(), processes_.end(), [](const Process& p) { return p.failed; });
}

int Supervisor::running() const {
  return static_cast<int>(
      std::count_if(processes_.begin(), processes_.end(), [](const Process& p) { return p.state == State::kRunning; }));
}

std::vector<std::string> Supervisor::TakeLog() { return std::exchange(log_, {}); }

}  // namespace cfsnav::deploy
