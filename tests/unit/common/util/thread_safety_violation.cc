// Compiled by thread_safety_check.sh, never linked: with CFSNAV_UNGUARDED_ACCESS defined it
// touches a CFSNAV_GUARDED_BY member without its mutex, which Clang's thread-safety analysis
// must refuse to compile; without it, the same class with the lock held must compile cleanly.
#include "common/util/mutex.h"

namespace cfsnav {

class Counter {
 public:
  void Increment() {
    MutexLock lock(&mu_);
    ++count_;
  }
#ifdef CFSNAV_UNGUARDED_ACCESS
  void IncrementWithoutTheLock() { ++count_; }
#endif

 private:
  Mutex mu_;
  int count_ CFSNAV_GUARDED_BY(mu_) = 0;
};

void Use() {
  Counter c;
  c.Increment();
}

}  // namespace cfsnav
