// Child processes: the one place that forks, execs, reaps and reads a child's output, for the
// launcher's learner and actors, cfsnav-eval's workers and the tests' binaries.
//
//   Subprocess::Exec(argv, options)  a program (argv[0] a path, or a name looked up on PATH);
//                                    one that cannot start exits 127
//   Subprocess::Fork(work, options)  a copy of this process running work(pipe_fd), for workers
//                                    that hold resources of their own (an EGL context, a Bullet
//                                    world); its exit code is what `work` returns
//   output: an exec'd program's stdout and stderr go into a pipe that ReadLines() reads line by
//           line (the default), or into options.output_file; a forked worker keeps this
//           process's stdout and stderr (its logs go where ours go) and writes its results to
//           the pipe it is given
//   niceness: the child lowers its own priority first (the launcher's validation runs)
//   stop_with_parent: the child gets SIGTERM when the thread that started it dies (a launcher
//           killed with -9 takes its cluster along; PR_SET_PDEATHSIG)
//
// A Subprocess is move-only; destroying one closes its pipe but leaves a child that still runs
// alone (Signal and Wait first). Not thread-safe: one thread owns each Subprocess; Fork from a
// process whose other threads hold locks at that moment (DDS) only with `work` that execs or
// does not touch them.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "common/util/status.h"

namespace cfsnav {

// How a child ended.
struct ExitStatus {
  int code = 0;    // the exit code, when `signal` is 0
  int signal = 0;  // the signal that ended it
  bool clean() const { return signal == 0 && code == 0; }
  std::string ToString() const;  // "exit 3", "signal 9"
  static ExitStatus FromWaitStatus(int status);
};

struct ChildOptions {
  std::string output_file;                         // Exec: empty for a pipe (ReadLines); else truncated and written
  std::map<std::string, std::string> environment;  // set on top of this process's
  bool stop_with_parent = true;
  int niceness = 0;            // > 0: the child runs at this nice value (lower priority), at most 19
  bool append_output = false;  // the output file is appended to instead of truncated
};

class Subprocess {
 public:
  static Expected<Subprocess> Exec(const std::vector<std::string>& argv, const ChildOptions& options = {});
  // options.output_file is not used: the worker writes to the pipe_fd it is given.
  static Expected<Subprocess> Fork(const std::function<int(int pipe_fd)>& work, const ChildOptions& options = {});

  Subprocess(Subprocess&& other) noexcept;
  Subprocess& operator=(Subprocess&& other) noexcept;
  Subprocess(const Subprocess&) = delete;
  Subprocess& operator=(const Subprocess&) = delete;
  ~Subprocess();

  pid_t pid() const { return pid_; }
  // The read end of the output pipe (non-blocking), -1 with an output file or once it closed.
  int output_fd() const { return fd_; }
  // Appends the complete lines the pipe holds now (without their '\n') to `lines`, and, once the
  // child closed its end, the unfinished last one. False once the pipe is closed and drained.
  bool ReadLines(std::vector<std::string>* lines);

  // The exit, once the child has ended (reaping it); nullopt while it runs.
  std::optional<ExitStatus> TryWait();
  // Waits up to `limit`; kDeadlineExceeded when it still runs then.
  Expected<ExitStatus> Wait(std::chrono::milliseconds limit);
  bool running() const { return pid_ > 0 && !exit_; }
  // Sends `signal` while the child has not been reaped.
  void Signal(int signal) const;
  // Gives the child up to a caller that tracks its pid itself (TryReap); the output pipe closes.
  pid_t Release();

 private:
  Subprocess(pid_t pid, int fd) : pid_(pid), fd_(fd) {}
  void CloseOutput();

  pid_t pid_ = -1;
  int fd_ = -1;
  std::string partial_;  // an unfinished output line
  std::optional<ExitStatus> exit_;
};

// For a released child: its exit once it ended (reaping it), nullopt while it runs.
std::optional<ExitStatus> TryReap(pid_t pid);

// Blocks until one of `children` has output to read, or `timeout` passes.
void WaitForOutput(std::span<Subprocess* const> children, std::chrono::milliseconds timeout);

}  // namespace cfsnav
