#include "common/util/mutex.h"

#include <chrono>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace cfsnav {
namespace {

using namespace std::chrono_literals;

TEST(CondVarTest, AWaitPastItsDeadlineReturnsFalseWithTheMutexHeld) {
  Mutex mu;
  CondVar cv;
  MutexLock lock(&mu);
  EXPECT_FALSE(cv.WaitUntil(&mu, std::chrono::steady_clock::now() - 1ms));
  EXPECT_FALSE(cv.WaitUntil(&mu, std::chrono::steady_clock::now() + 5ms));
}

// A waiter sees what the notifier changed under the mutex (TSan runs this: label concurrency).
TEST(CondVarTest, NotifyAllWakesEveryWaiterWhichSeesTheChange) {
  Mutex mu;
  CondVar cv;
  bool ready = false;
  int woken = 0;
  std::vector<std::thread> waiters;
  for (int i = 0; i < 3; ++i) {
    waiters.emplace_back([&] {
      MutexLock lock(&mu);
      const auto deadline = std::chrono::steady_clock::now() + 30s;
      while (!ready && cv.WaitUntil(&mu, deadline)) {
      }
      if (ready) ++woken;
    });
  }
  {
    MutexLock lock(&mu);
    ready = true;
  }
  cv.NotifyAll();
  for (auto& t : waiters) t.join();
  MutexLock lock(&mu);
  EXPECT_EQ(woken, 3);
}

}  // namespace
}  // namespace cfsnav
