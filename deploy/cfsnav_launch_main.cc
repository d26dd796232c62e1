// cfsnav-launch: the local cluster. Starts the learner and N actors as separate processes,
// prefixes their output lines with the process name, restarts a crashed actor or learner
// (which resumes from its checkpoint) with exponential backoff, prints a progress line every
// few seconds (from the learner's metrics log), and on SIGINT/SIGTERM stops everything
// cleanly (SIGTERM to the actors, then to the learner, then SIGKILL after --stop-timeout). --duration and --max-updates
// end the run by themselves. Exit code: 0 when every process ended well, 1 when one failed for good (more than
// --max-restarts crashes), 2 for bad input.
//   build/bin/cfsnav-launch --config configs/quickstart.pbtxt [--actors N] [--run-dir DIR]
//
//   launch --fork/exec--> cfsnav-learner --config C --run-dir D
//          --fork/exec--> cfsnav-actor --config C --actor-id K   (K = 0..N-1)
//          <--pipes--     their stdout+stderr, line by line, prefixed
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "common/config/config_cli.h"
#include "common/metrics/metrics_record.h"
#include "common/util/stop_signal.h"

namespace {

using namespace cfsnav;
using Clock = std::chrono::steady_clock;

struct Child {
  std::string name;
  std::vector<std::string> args;
  pid_t pid = -1;
  int out_fd = -1;
  std::string partial;  // an unfinished output line
  int crashes = 0;
  Clock::time_point restart_at{};
  bool done = false;  // exited 0, or given up on
  bool failed = false;
};

Child MakeChild(std::string name, std::vector<std::string> args) {
  Child c;
  c.name = std::move(name);
  c.args = std::move(args);
  return c;
}

bool Start(Child* c) {
  int fds[2];
  if (::pipe(fds) != 0) return false;
  const pid_t launcher = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) return false;
  if (pid == 0) {
    // A launcher that dies without stopping its children (kill -9, a crash) takes them along:
    // SIGTERM, which they handle as a clean stop (the learner writes its final checkpoint).
    // Without it they ran on for ever as orphans, simulating and training for no one. Their
    // writes to the dead launcher's pipe then fail quietly: SIGPIPE stays ignored, as the
    // launcher set it and exec keeps it. The launcher is single-threaded, so "the thread that
    // forked exits" is "the launcher exits".
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != launcher) ::_exit(127);  // it died before prctl took effect
    ::dup2(fds[1], STDOUT_FILENO);
    ::dup2(fds[1], STDERR_FILENO);
    ::close(fds[0]);
    ::close(fds[1]);
    std::vector<char*> argv;
    for (auto& a : c->args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    std::fprintf(stderr, "cannot run %s: %s\n", argv[0], std::strerror(errno));
    ::_exit(127);
  }
  ::close(fds[1]);
  ::fcntl(fds[0], F_SETFL, O_NONBLOCK);
  c->pid = pid;
  c->out_fd = fds[0];
  return true;
}

void Drain(Child* c, bool flush) {
  char buf[4096];
  while (c->out_fd >= 0) {
    const ssize_t n = ::read(c->out_fd, buf, sizeof(buf));
    if (n <= 0) break;
    c->partial.append(buf, static_cast<std::size_t>(n));
  }
  std::size_t pos;
  while ((pos = c->partial.find('\n')) != std::string::npos) {
    std::cout << "[" << c->name << "] " << c->partial.substr(0, pos) << "\n";
    c->partial.erase(0, pos + 1);
  }
  if (flush && !c->partial.empty()) {
    std::cout << "[" << c->name << "] " << c->partial << "\n";
    c->partial.clear();
  }
  std::cout.flush();
}

}  // namespace

int main(int argc, char** argv) {
  FlagParser flags("cfsnav-launch", "Run the learner and N actors on this machine (the local cluster).");
  CommonFlags common;
  AddCommonFlags(&flags, &common);
  int64_t actors = -1, max_updates = -1, max_restarts = 5;
  double duration = 0, stop_timeout = 20;
  std::string run_dir;
  flags.AddInt("actors", &actors, "actor processes (default: actor.num_actors)");
  flags.AddString("run-dir", &run_dir, "run directory (default: learner.run_dir)");
  flags.AddDouble("duration", &duration, "stop after this many seconds (0: until the learner ends or a signal)");
  flags.AddInt("max-updates", &max_updates, "stop when the learner reaches this many updates");
  flags.AddInt("max-restarts", &max_restarts, "crashes after which a process is given up (default 5)");
  flags.AddDouble("stop-timeout", &stop_timeout, "seconds to wait after SIGTERM before SIGKILL (default 20)");
  MainSpec spec{
      "launch", &flags, &common, nullptr, [&](const config::Config& cfg) -> Status {
        const int n = static_cast<int>(actors >= 0 ? actors : cfg.actor().num_actors());
        if (n < 1 || n > 256) return InvalidArgument("--actors = " + std::to_string(n) + ": must be in [1, 256]");
        const std::string dir = run_dir.empty() ? cfg.learner().run_dir() : run_dir;
        const std::string bin = std::filesystem::canonical("/proc/self/exe").parent_path().string();
        std::vector<std::string> shared = {"--config", common.config_path};
        for (const auto& s : common.overrides) shared.insert(shared.end(), {"--set", s});
        if (!common.log_level.empty()) shared.insert(shared.end(), {"--log-level", common.log_level});
        std::vector<Child> children;
        Child learner = MakeChild("learner", {bin + "/cfsnav-learner", "--run-dir", dir});
        learner.args.insert(learner.args.end(), shared.begin(), shared.end());
        if (max_updates >= 0)
          learner.args.insert(learner.args.end(), {"--set", "learner.max_updates=" + std::to_string(max_updates)});
        children.push_back(learner);
        for (int k = 0; k < n; ++k) {
          Child a = MakeChild("actor-" + std::to_string(k), {bin + "/cfsnav-actor", "--actor-id", std::to_string(k)});
          a.args.insert(a.args.end(), shared.begin(), shared.end());
          children.push_back(a);
        }
        const std::atomic<bool>& signalled = InstallStopSignal();
        std::signal(SIGPIPE, SIG_IGN);
        for (auto& c : children) {
          if (!Start(&c)) return Internal("cannot start " + c.name + ": " + std::strerror(errno));
        }
        std::cout << "cfsnav-launch: learner + " << n << " actors, run directory " << dir << "\n";
        const auto started = Clock::now();
        auto last_progress = started;
        bool stopping = false, learner_signalled = false;
        Clock::time_point stop_deadline{};
        while (true) {
          std::vector<pollfd> fds;
          for (auto& c : children) {
            if (c.out_fd >= 0) fds.push_back({c.out_fd, POLLIN, 0});
          }
          ::poll(fds.data(), fds.size(), 200);
          for (auto& c : children) Drain(&c, false);
          const auto now = Clock::now();
          // Reap exits; restart crashes with backoff.
          for (auto& c : children) {
            if (c.pid <= 0) continue;
            int status = 0;
            if (::waitpid(c.pid, &status, WNOHANG) != c.pid) continue;
            Drain(&c, true);
            ::close(c.out_fd);
            c.out_fd = -1;
            c.pid = -1;
            const bool clean = WIFEXITED(status) && WEXITSTATUS(status) == 0;
            if (clean || stopping) {
              c.done = true;
              c.failed = !clean && !(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM);
              continue;
            }
            if (WIFEXITED(status) && WEXITSTATUS(status) == kExitBadInput) {
              std::cout << "cfsnav-launch: " << c.name << " refused its input (exit 2): not restarting\n";
              c.done = c.failed = true;
              continue;
            }
            if (++c.crashes > max_restarts) {
              std::cout << "cfsnav-launch: " << c.name << " crashed " << c.crashes << " times: giving up\n";
              c.done = c.failed = true;
              continue;
            }
            const auto backoff = std::chrono::milliseconds(500 << std::min(c.crashes - 1, 5));
            std::cout << "cfsnav-launch: " << c.name << " ended ("
                      << (WIFSIGNALED(status) ? "signal " + std::to_string(WTERMSIG(status))
                                              : "exit " + std::to_string(WEXITSTATUS(status)))
                      << "); restarting in " << backoff.count() << " ms\n";
            c.restart_at = now + backoff;
          }
          for (auto& c : children) {
            if (!stopping && !c.done && c.pid < 0 && now >= c.restart_at) Start(&c);
          }
          // The learner finished (max updates): the run is over.
          const bool learner_finished = children[0].done;
          const bool timed_out = duration > 0 && std::chrono::duration<double>(now - started).count() >= duration;
          if (!stopping && (signalled || learner_finished || timed_out)) {
            stopping = true;
            stop_deadline = now + std::chrono::milliseconds(static_cast<int64_t>(stop_timeout * 1000));
            std::cout << "cfsnav-launch: stopping ("
                      << (signalled          ? "signal"
                          : learner_finished ? "learner finished"
                                             : "duration")
                      << ")\n";
            // Actors first: their final batches still reach the learner, which stops once they are gone.
            for (std::size_t i = 1; i < children.size(); ++i) {
              if (children[i].pid > 0) ::kill(children[i].pid, SIGTERM);
            }
          }
          if (stopping && !learner_signalled && children[0].pid > 0 &&
              std::all_of(children.begin() + 1, children.end(), [](const Child& c) { return c.pid < 0; })) {
            learner_signalled = true;
            ::kill(children[0].pid, SIGTERM);
          }
          if (stopping && now >= stop_deadline) {
            for (auto& c : children) {
              if (c.pid > 0) {
                std::cout << "cfsnav-launch: " << c.name << " did not stop in time: SIGKILL\n";
                ::kill(c.pid, SIGKILL);
                c.failed = true;
              }
            }
          }
          // Stopping restarts nothing: once every process has exited, the run is over.
          if (stopping && std::all_of(children.begin(), children.end(), [](const Child& c) { return c.pid < 0; }))
            break;
          if (std::chrono::duration<double>(now - last_progress).count() >= 5.0) {
            last_progress = now;
            if (const auto m = metrics::ReadLastMetricsRecord(dir + "/metrics.jsonl"); m.ok()) {
              const auto field = [&m](const char* name) { return m->Get(name).value_or(0.0); };
              std::printf(
                  "cfsnav-launch: %.0fs | updates %.0f | env steps %.0f | replay %.0f | policy v%.0f | episodes %.0f | "
                  "success %.2f | alive %d/%d\n",
                  std::chrono::duration<double>(now - started).count(), field("update"), field("env_steps"),
                  field("replay_size"), field("policy_version"), field("episodes"), field("success_rate"),
                  static_cast<int>(
                      std::count_if(children.begin(), children.end(), [](const Child& c) { return c.pid > 0; })),
                  static_cast<int>(children.size()));
              std::fflush(stdout);
            }
          }
        }
        const bool failed = std::any_of(children.begin(), children.end(), [](const Child& c) { return c.failed; });
        std::cout << "cfsnav-launch: done" << (failed ? " (a process failed)" : "") << "\n";
        return failed ? Internal("a process failed for good") : Status::Ok();
      }};
  return RunMain(spec, argc, argv);
}
