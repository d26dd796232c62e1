// A mutex, its scoped lock and a condition variable that Clang's thread-safety analysis
// understands (-Wthread-safety; libstdc++'s std::mutex carries no annotations, so the analysis
// would check nothing on it), and the annotation macros, as Reverb and Abseil do:
//
//   class Table {
//     void Add(int v) CFSNAV_EXCLUDES(mu_) { MutexLock lock(&mu_); items_.push_back(v); }
//     void AddLocked(int v) CFSNAV_REQUIRES(mu_);     // the caller holds mu_
//     mutable Mutex mu_;
//     std::vector<int> items_ CFSNAV_GUARDED_BY(mu_);  // touched without mu_: a compile error
//   };
//
// Clang trees build with -Wthread-safety -Werror=thread-safety (CMakeLists.txt); with GCC the
// macros expand to nothing. Mutex and CondVar are thread-safe, as their std counterparts.
#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>

#if defined(__clang__)
#define CFSNAV_THREAD_ANNOTATION(x) __attribute__((x))
#else
#define CFSNAV_THREAD_ANNOTATION(x)
#endif

#define CFSNAV_CAPABILITY(name) CFSNAV_THREAD_ANNOTATION(capability(name))
#define CFSNAV_SCOPED_CAPABILITY CFSNAV_THREAD_ANNOTATION(scoped_lockable)
#define CFSNAV_GUARDED_BY(mu) CFSNAV_THREAD_ANNOTATION(guarded_by(mu))
#define CFSNAV_PT_GUARDED_BY(mu) CFSNAV_THREAD_ANNOTATION(pt_guarded_by(mu))
#define CFSNAV_REQUIRES(...) CFSNAV_THREAD_ANNOTATION(requires_capability(__VA_ARGS__))
#define CFSNAV_EXCLUDES(...) CFSNAV_THREAD_ANNOTATION(locks_excluded(__VA_ARGS__))
#define CFSNAV_ACQUIRE(...) CFSNAV_THREAD_ANNOTATION(acquire_capability(__VA_ARGS__))
#define CFSNAV_RELEASE(...) CFSNAV_THREAD_ANNOTATION(release_capability(__VA_ARGS__))

namespace cfsnav {

class CFSNAV_CAPABILITY("mutex") Mutex {
 public:
  Mutex() = default;
  Mutex(const Mutex&) = delete;
  Mutex& operator=(const Mutex&) = delete;

  void Lock() CFSNAV_ACQUIRE() { mu_.lock(); }
  void Unlock() CFSNAV_RELEASE() { mu_.unlock(); }

 private:
  friend class CondVar;
  std::mutex mu_;
};

// Holds `mu` from construction to destruction.
class CFSNAV_SCOPED_CAPABILITY MutexLock {
 public:
  explicit MutexLock(Mutex* mu) CFSNAV_ACQUIRE(mu) : mu_(mu) { mu_->Lock(); }
  ~MutexLock() CFSNAV_RELEASE() { mu_->Unlock(); }
  MutexLock(const MutexLock&) = delete;
  MutexLock& operator=(const MutexLock&) = delete;

 private:
  Mutex* const mu_;
};

// Waits release `mu` while blocked and hold it again when they return, as
// std::condition_variable's do. Spurious wake-ups happen: wait in a loop on the condition.
class CondVar {
 public:
  void Wait(Mutex* mu) CFSNAV_REQUIRES(mu) {
    std::unique_lock<std::mutex> lock(mu->mu_, std::adopt_lock);
    cv_.wait(lock);
    lock.release();  // still held: the caller's MutexLock releases it
  }
  // false when `deadline` passed.
  bool WaitUntil(Mutex* mu, std::chrono::steady_clock::time_point deadline) CFSNAV_REQUIRES(mu) {
    std::unique_lock<std::mutex> lock(mu->mu_, std::adopt_lock);
    const bool woken = cv_.wait_until(lock, deadline) == std::cv_status::no_timeout;
    lock.release();
    return woken;
  }
  void NotifyOne() { cv_.notify_one(); }
  void NotifyAll() { cv_.notify_all(); }

 private:
  std::condition_variable cv_;
};

}  // namespace cfsnav
