#include "learner/replay/rate_limiter.h"

#include <algorithm>
#include <cmath>

namespace cfsnav::learner::replay {

RateLimiter::RateLimiter(RateLimiterOptions o)
    : options_(o),
      min_diff_(o.samples_per_insert * static_cast<double>(o.min_size_to_sample) - o.error_buffer),
      max_diff_(o.samples_per_insert * static_cast<double>(o.min_size_to_sample) + o.error_buffer) {}

RateLimiter::~RateLimiter() { Close(); }

bool RateLimiter::CanInsertLocked(int64_t items) const {
  if (inserts_ + items <= options_.min_size_to_sample) return true;
  const double diff = static_cast<double>(inserts_) * options_.samples_per_insert - static_cast<double>(samples_);
  return diff + static_cast<double>(items) * options_.samples_per_insert <= max_diff_;
}

bool RateLimiter::CanSampleLocked(int64_t items) const {
  if (inserts_ < options_.min_size_to_sample) return false;
  const double diff = static_cast<double>(inserts_) * options_.samples_per_insert - static_cast<double>(samples_);
  return diff - static_cast<double>(items) >= min_diff_;
}

bool RateLimiter::CanInsert(int64_t items) const {
  MutexLock lock(&mu_);
  return CanInsertLocked(items);
}

bool RateLimiter::CanSample(int64_t items) const {
  MutexLock lock(&mu_);
  return CanSampleLocked(items);
}

Status RateLimiter::AwaitAndInsert(int64_t items, std::chrono::milliseconds timeout) {
  MutexLock lock(&mu_);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!closed_ && !CanInsertLocked(items) && cv_.WaitUntil(&mu_, deadline)) {
  }
  if (!closed_ && !CanInsertLocked(items)) {
    return DeadlineExceeded("rate limiter: insert of " + std::to_string(items) + " waited " +
                            std::to_string(timeout.count()) + " ms (the learner is behind)");
  }
  if (closed_) return Cancelled("rate limiter closed");
  inserts_ += items;
  cv_.NotifyAll();
  return Status::Ok();
}

Status RateLimiter::AwaitAndSample(int64_t items, std::chrono::milliseconds timeout) {
  MutexLock lock(&mu_);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!closed_ && !CanSampleLocked(items) && cv_.WaitUntil(&mu_, deadline)) {
  }
  if (!closed_ && !CanSampleLocked(items)) {
    return DeadlineExceeded("rate limiter: sample of " + std::to_string(items) + " waited " +
                            std::to_string(timeout.count()) + " ms (not enough new data)");
  }
  if (closed_) return Cancelled("rate limiter closed");
  samples_ += items;
  cv_.NotifyAll();
  return Status::Ok();
}

void RateLimiter::Restore(int64_t held, int64_t saved_inserts, int64_t saved_samples, int64_t batch) {
  MutexLock lock(&mu_);
  inserts_ = held;
  samples_ = 0;
  if (held < options_.min_size_to_sample) return;
  const double spi = options_.samples_per_insert;
  // One sample short of the top: the rounding below may add up to one.
  const double lowest = min_diff_ + static_cast<double>(batch), highest = max_diff_ - spi - 1;
  const double saved = static_cast<double>(saved_inserts) * spi - static_cast<double>(saved_samples);
  const double diff = lowest <= highest ? std::clamp(saved, lowest, highest) : (min_diff_ + max_diff_) / 2;
  samples_ = static_cast<int64_t>(std::floor(static_cast<double>(held) * spi - diff));
  cv_.NotifyAll();
}

void RateLimiter::Close() {
  MutexLock lock(&mu_);
  closed_ = true;
  cv_.NotifyAll();
}

int64_t RateLimiter::inserts() const {
  MutexLock lock(&mu_);
  return inserts_;
}

int64_t RateLimiter::samples() const {
  MutexLock lock(&mu_);
  return samples_;
}

}  // namespace cfsnav::learner::replay
