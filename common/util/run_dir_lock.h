// One process per run directory: an exclusive advisory lock (flock) on <dir>/<name>.lock,
// held for the lock object's life and released by the kernel when the process dies (kill -9
// included), so a restarted learner gets it back at once. The file holds the holder's pid,
// for the error a second process gets. Thread-compatible.
#pragma once

#include <memory>
#include <string>

#include "common/util/status.h"

namespace cfsnav {

class RunDirLock {
 public:
  // kFailedPrecondition naming the directory and the holder's pid when another process holds it.
  static Expected<std::unique_ptr<RunDirLock>> Acquire(const std::string& dir, const std::string& name);
  ~RunDirLock();
  RunDirLock(const RunDirLock&) = delete;
  RunDirLock& operator=(const RunDirLock&) = delete;

 private:
  explicit RunDirLock(int fd) : fd_(fd) {}
  int fd_;
};

}  // namespace cfsnav
