#include "common/util/subprocess.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <thread>
#include <utility>

namespace cfsnav {
namespace {

// In the child, before it runs anything else: the parent-death signal, the environment, the
// nice value and, with `redirect`, its stdout and stderr (into the file, else the pipe). The
// child is single-threaded after fork, so setenv is safe there.
void PrepareChild(const ChildOptions& options, pid_t parent, int pipe_write, bool redirect) {
  if (options.stop_with_parent) {
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);  // the parent died before prctl took effect
  }
  if (redirect) {
    int out = pipe_write;
    if (!options.output_file.empty()) {
      out = ::open(options.output_file.c_str(),
                   O_WRONLY | O_CREAT | O_CLOEXEC | (options.append_output ? O_APPEND : O_TRUNC), 0644);
      if (out < 0) ::_exit(127);
    }
    ::dup2(out, STDOUT_FILENO);
    ::dup2(out, STDERR_FILENO);
  }
  for (const auto& [name, value] : options.environment) ::setenv(name.c_str(), value.c_str(), 1);
  if (options.niceness > 0) ::setpriority(PRIO_PROCESS, 0, std::min(options.niceness, 19));
}

// Forks with the output set up; in the child runs child(pipe write end) (which does not
// return), in the parent returns the child's pid and the pipe's read end (-1 without one). `redirect`: the child's
// stdout and stderr go to the pipe or the output file (Exec); else it keeps ours and has the pipe (Fork).
template <typename ChildBody>
Expected<std::pair<pid_t, int>> Start(const ChildOptions& options, const std::string& what, bool redirect,
                                      ChildBody child) {
  int fds[2] = {-1, -1};
  const bool piped = !redirect || options.output_file.empty();
  if (piped && ::pipe2(fds, O_CLOEXEC) != 0) return Internal(what + ": pipe: " + std::strerror(errno));
  const pid_t parent = ::getpid();
  std::fflush(nullptr);  // what this process buffered is not written twice
  const pid_t pid = ::fork();
  if (pid < 0) {
    const std::string why = std::strerror(errno);
    if (piped) {
      ::close(fds[0]);
      ::close(fds[1]);
    }
    return Internal(what + ": fork: " + why);
  }
  if (pid == 0) {
    if (piped) ::close(fds[0]);
    PrepareChild(options, parent, fds[1], redirect);
    child(fds[1]);  // does not return
    std::_Exit(127);
  }
  if (piped) {
    ::close(fds[1]);
    ::fcntl(fds[0], F_SETFL, O_NONBLOCK);
  }
  return std::pair<pid_t, int>(pid, piped ? fds[0] : -1);
}

}  // namespace

std::string ExitStatus::ToString() const {
  return signal != 0 ? "signal " + std::to_string(signal) : "exit " + std::to_string(code);
}

ExitStatus ExitStatus::FromWaitStatus(int status) {
  if (WIFSIGNALED(status)) return {.code = 0, .signal = WTERMSIG(status)};
  return {.code = WIFEXITED(status) ? WEXITSTATUS(status) : 0, .signal = 0};
}

Expected<Subprocess> Subprocess::Exec(const std::vector<std::string>& argv, const ChildOptions& options) {
  if (argv.empty() || argv[0].empty()) return InvalidArgument("Subprocess::Exec: no program given");
  // argv is built before fork: the child only execs.
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  CFSNAV_ASSIGN_OR_RETURN(const auto started, Start(options, argv[0], /*redirect=*/true, [&](int) {
                            ::execvp(args[0], args.data());
                            std::fprintf(stderr, "cannot run %s: %s\n", args[0], std::strerror(errno));
                            ::_exit(127);
                          }));
  return Subprocess(started.first, started.second);
}

Expected<Subprocess> Subprocess::Fork(const std::function<int(int pipe_fd)>& work, const ChildOptions& options) {
  CFSNAV_ASSIGN_OR_RETURN(const auto started, Start(options, "worker", /*redirect=*/false, [&](int pipe_fd) {
                            const int code = work(pipe_fd);
                            std::fflush(nullptr);
                            std::_Exit(code);  // no atexit handlers or static destructors of the parent's state
                          }));
  return Subprocess(started.first, started.second);
}

Subprocess::Subprocess(Subprocess&& other) noexcept
    : pid_(other.pid_), fd_(other.fd_), partial_(std::move(other.partial_)), exit_(other.exit_) {
  other.pid_ = -1;
  other.fd_ = -1;
}

Subprocess& Subprocess::operator=(Subprocess&& other) noexcept {
  if (this != &other) {
    CloseOutput();
    pid_ = other.pid_;
    fd_ = other.fd_;
    partial_ = std::move(other.partial_);
    exit_ = other.exit_;
    other.pid_ = -1;
    other.fd_ = -1;
  }
  return *this;
}

Subprocess::~Subprocess() { CloseOutput(); }

void Subprocess::CloseOutput() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool Subprocess::ReadLines(std::vector<std::string>* lines) {
  bool closed = fd_ < 0;
  char buffer[65536];
  while (!closed) {
    const ssize_t n = ::read(fd_, buffer, sizeof buffer);
    if (n > 0) {
      partial_.append(buffer, static_cast<std::size_t>(n));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
    closed = true;  // end of output (or an error that ends it)
    CloseOutput();
  }
  std::size_t start = 0;
  for (std::size_t nl; (nl = partial_.find('\n', start)) != std::string::npos; start = nl + 1) {
    lines->push_back(partial_.substr(start, nl - start));
  }
  partial_.erase(0, start);
  if (closed && !partial_.empty()) {
    lines->push_back(std::move(partial_));
    partial_.clear();
  }
  return !closed;
}

std::optional<ExitStatus> TryReap(pid_t pid) {
  int status = 0;
  pid_t got;
  do {
    got = ::waitpid(pid, &status, WNOHANG);
  } while (got < 0 && errno == EINTR);
  if (got == pid) return ExitStatus::FromWaitStatus(status);
  if (got < 0) return ExitStatus{.code = -1, .signal = 0};  // not a child of ours (reaped elsewhere): unknown
  return std::nullopt;
}

std::optional<ExitStatus> Subprocess::TryWait() {
  if (!exit_ && pid_ > 0) exit_ = TryReap(pid_);
  return exit_;
}

Expected<ExitStatus> Subprocess::Wait(std::chrono::milliseconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (!TryWait()) {
    if (std::chrono::steady_clock::now() >= end) {
      return DeadlineExceeded("pid " + std::to_string(pid_) + " still runs after " + std::to_string(limit.count()) +
                              " ms");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return *exit_;
}

void Subprocess::Signal(int signal) const {
  if (pid_ > 0 && !exit_) ::kill(pid_, signal);
}

pid_t Subprocess::Release() {
  CloseOutput();
  const pid_t pid = pid_;
  pid_ = -1;
  return pid;
}

void WaitForOutput(std::span<Subprocess* const> children, std::chrono::milliseconds timeout) {
  std::vector<pollfd> fds;
  for (const Subprocess* c : children) {
    if (c->output_fd() >= 0) fds.push_back({c->output_fd(), POLLIN, 0});
  }
  if (fds.empty()) {
    std::this_thread::sleep_for(timeout);
    return;
  }
  ::poll(fds.data(), fds.size(), static_cast<int>(timeout.count()));
}

}  // namespace cfsnav
