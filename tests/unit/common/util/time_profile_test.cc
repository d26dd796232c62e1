#include "common/util/time_profile.h"

#include <chrono>
#include <thread>

#include <gtest/gtest.h>

namespace cfsnav {
namespace {

using namespace std::chrono_literals;

enum class Part { kA, kB };

TEST(TimeProfileTest, LapsAddUpToTheTimeSinceTheFirstLapBegan) {
  const auto started = std::chrono::steady_clock::now();
  TimeProfile<Part, 2> profile;
  std::this_thread::sleep_for(20ms);
  profile.Lap(Part::kA);
  std::this_thread::sleep_for(30ms);
  profile.Lap(Part::kB);
  profile.Lap(Part::kA);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  EXPECT_GE(profile.seconds(Part::kA), 0.020);
  EXPECT_GE(profile.seconds(Part::kB), 0.030);
  EXPECT_LE(profile.total(), elapsed);
  EXPECT_DOUBLE_EQ(profile.total(), profile.seconds(Part::kA) + profile.seconds(Part::kB));
}

TEST(TimeProfileTest, SkippedTimeCountsInNoPart) {
  TimeProfile<Part, 2> profile;
  std::this_thread::sleep_for(50ms);
  profile.Skip();
  profile.Lap(Part::kA);
  // Sleeping is a lower bound; what was skipped must not appear at all (well under the 50 ms).
  EXPECT_LT(profile.total(), 0.040);
}

TEST(TimeProfileTest, ASplitLapGivesTheBusyPartItsSecondsAndTheRestTheWait) {
  TimeProfile<Part, 2> profile;
  const double cpu_before = ThreadCpuSeconds();
  std::this_thread::sleep_for(30ms);  // a blocked call: almost no CPU
  profile.Lap(Part::kA, ThreadCpuSeconds() - cpu_before, Part::kB);
  EXPECT_LT(profile.seconds(Part::kA), 0.010);
  EXPECT_GE(profile.seconds(Part::kB), 0.020);
  // More busy seconds than the lap had: the lap is all busy, nothing is negative.
  TimeProfile<Part, 2> over;
  over.Lap(Part::kA, 1e9, Part::kB);
  EXPECT_EQ(over.seconds(Part::kB), 0.0);
  EXPECT_DOUBLE_EQ(over.total(), over.seconds(Part::kA) + over.seconds(Part::kB));
}

TEST(TimeProfileTest, ThreadCpuSecondsCountsWorkNotSleep) {
  const double before = ThreadCpuSeconds();
  std::this_thread::sleep_for(30ms);
  EXPECT_LT(ThreadCpuSeconds() - before, 0.010);
  volatile double x = 0;
  for (int i = 0; i < 20000000; ++i) x = x + 1e-9 * i;
  EXPECT_GT(ThreadCpuSeconds() - before, 0.001);
}

}  // namespace
}  // namespace cfsnav
