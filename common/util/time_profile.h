// Where a loop's wall time goes: seconds summed per part since the profile was made. Laps are
// taken on one steady clock, each one ending where the previous one did, so the parts add up to
// the time since the first lap began: nothing is counted twice or left between two parts. The
// profiles processes report (actor_status.idl's seconds_*, the learner's learner_seconds_* metrics) are
// made of these. A value type; not thread-safe: one per thread (a reader of another thread's
// profile takes a copy under that thread's lock).
#pragma once

#include <time.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstddef>

namespace cfsnav {

// `Part` is an enum whose values are 0 .. kParts - 1.
template <typename Part, std::size_t kParts>
class TimeProfile {
 public:
  using Clock = std::chrono::steady_clock;

  TimeProfile() : lap_started_(Clock::now()) {}

  // Adds the time since the previous lap (or since the profile was made) to `part`.
  void Lap(Part part) {
    const Clock::time_point now = Clock::now();
    seconds_[static_cast<std::size_t>(part)] += std::chrono::duration<double>(now - lap_started_).count();
    lap_started_ = now;
  }
  // The same, the lap split: up to `first_seconds` of it to `first`, the rest to `rest` (a call
  // that blocked: its thread's CPU time to the work, the remainder to the wait).
  void Lap(Part first, double first_seconds, Part rest) {
    const Clock::time_point now = Clock::now();
    const double lap = std::chrono::duration<double>(now - lap_started_).count();
    const double busy = std::clamp(first_seconds, 0.0, lap);
    seconds_[static_cast<std::size_t>(first)] += busy;
    seconds_[static_cast<std::size_t>(rest)] += lap - busy;
    lap_started_ = now;
  }
  // Starts the next lap now: the time since the previous one is counted in no part (it was
  // spent outside the code this profile covers).
  void Skip() { lap_started_ = Clock::now(); }

  double seconds(Part part) const { return seconds_[static_cast<std::size_t>(part)]; }
  double total() const {
    double sum = 0;
    for (double s : seconds_) sum += s;
    return sum;
  }

 private:
  Clock::time_point lap_started_;
  std::array<double, kParts> seconds_{};
};

// The CPU time the calling thread has used, in seconds (CLOCK_THREAD_CPUTIME_ID).
inline double ThreadCpuSeconds() {
  timespec t{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace cfsnav
