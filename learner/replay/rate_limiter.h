// Samples-per-insert rate limiter with Reverb's semantics (reverb/cc/rate_limiter.h): it keeps
// the ratio of sampled to inserted items near samples_per_insert whatever the number of
// actors, by blocking inserts when the learner falls behind and samples when actors do.
//
//   diff = inserts * samples_per_insert - samples
//   an insert may proceed when inserts < min_size_to_sample, or diff + spi <= max_diff
//   a sample may proceed when inserts >= min_size_to_sample and diff - 1 >= min_diff
//   with min_diff = spi * min_size - error_buffer, max_diff = spi * min_size + error_buffer
//
// Samples are counted per sampled item (a batch of 128 is 128 samples).
// Thread-safe. Every wait has a timeout; Close() wakes all waiters, which then fail with
// kCancelled. The destructor closes it.
#pragma once

#include <chrono>
#include <cstdint>

#include "common/util/mutex.h"
#include "common/util/status.h"

namespace cfsnav::learner::replay {

struct RateLimiterOptions {
  double samples_per_insert = 16;
  int64_t min_size_to_sample = 1000;
  double error_buffer = 4096;
};

class RateLimiter {
 public:
  explicit RateLimiter(RateLimiterOptions options);
  ~RateLimiter();

  // Waits up to `timeout` until `items` inserts may proceed, then counts them. kDeadlineExceeded
  // on timeout, kCancelled once closed.
  Status AwaitAndInsert(int64_t items, std::chrono::milliseconds timeout);
  // Waits until `items` samples may proceed, then counts them.
  Status AwaitAndSample(int64_t items, std::chrono::milliseconds timeout);
  // Whether an insert / a sample of `items` could proceed now (no waiting, no counting).
  bool CanInsert(int64_t items) const;
  bool CanSample(int64_t items) const;

  // Resumes with a restored buffer that holds `held` transitions, from the counters persisted
  // beside it. Below min_size_to_sample it refills as a new limiter would. Otherwise the saved
  // deviation from the ratio (saved_inserts * spi - saved_samples) is taken over, clamped into
  // the range where an insert of one and a sample of `batch` may both proceed at once: whatever
  // was saved, a restored limiter can neither block inserts nor samples for good (Reverb's users
  // met a restored limiter that blocked every insert, reverb #103). Before any insert or sample.
  void Restore(int64_t held, int64_t saved_inserts, int64_t saved_samples, int64_t batch);

  void Close();

  int64_t inserts() const;
  int64_t samples() const;

 private:
  bool CanInsertLocked(int64_t items) const CFSNAV_REQUIRES(mu_);
  bool CanSampleLocked(int64_t items) const CFSNAV_REQUIRES(mu_);

  const RateLimiterOptions options_;
  const double min_diff_, max_diff_;
  mutable Mutex mu_;
  CondVar cv_;
  int64_t inserts_ CFSNAV_GUARDED_BY(mu_) = 0;
  int64_t samples_ CFSNAV_GUARDED_BY(mu_) = 0;
  bool closed_ CFSNAV_GUARDED_BY(mu_) = false;
};

}  // namespace cfsnav::learner::replay
