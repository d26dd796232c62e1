// Metrics of a process in one registry, exposed in the Prometheus text format (0.0.4):
//   Counter   monotonic, Inc(n)             e.g. cfsnav_ingest_batches_total
//   Gauge     Set(v) / Add(v)               e.g. cfsnav_replay_size
//   Histogram Observe(v) into fixed buckets e.g. cfsnav_update_seconds
// A metric is a family name plus label values ({"actor", "3"}); asking for the same name and
// labels again returns the same object, so callers keep pointers. Updates are lock-free
// atomics (cheap on hot paths); registration and Text() take the registry's mutex. Names must
// match [a-zA-Z_:][a-zA-Z0-9_:]* and a family keeps the type and help it was first made with.
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "common/util/mutex.h"

namespace cfsnav::metrics {

using Labels = std::vector<std::pair<std::string, std::string>>;

class Counter {
 public:
  void Inc(uint64_t n = 1) { value_.fetch_add(n, std::memory_order_relaxed); }
  // For counters mirrored from a source that keeps its own count (never lowers the value).
  void SetTotal(uint64_t total);
  uint64_t value() const { return value_.load(std::memory_order_relaxed); }

 private:
  std::atomic<uint64_t> value_{0};
};

class Gauge {
 public:
  void Set(double v) { value_.store(v, std::memory_order_relaxed); }
  void Add(double v);
  double value() const { return value_.load(std::memory_order_relaxed); }

 private:
  std::atomic<double> value_{0};
};

class Histogram {
 public:
  explicit Histogram(std::vector<double> upper_bounds);
  void Observe(double v);
  const std::vector<double>& upper_bounds() const { return bounds_; }
  // Cumulative counts per bound (then +Inf), sum and count, read consistently enough for scrapes.
  std::vector<uint64_t> CumulativeCounts() const;
  double sum() const { return sum_.load(std::memory_order_relaxed); }

 private:
  std::vector<double> bounds_;
  std::unique_ptr<std::atomic<uint64_t>[]> counts_;  // per bucket, the last one +Inf
  std::atomic<double> sum_{0};
};

class Registry {
 public:
  Counter* GetCounter(const std::string& name, const std::string& help, const Labels& labels = {});
  Gauge* GetGauge(const std::string& name, const std::string& help, const Labels& labels = {});
  Histogram* GetHistogram(const std::string& name, const std::string& help, std::vector<double> upper_bounds,
                          const Labels& labels = {});
  // Drops every metric of `name` with these labels (an actor that is gone for good).
  void Remove(const std::string& name, const Labels& labels);

  std::string Text() const;  // the Prometheus exposition

 private:
  enum class Type { kCounter, kGauge, kHistogram };
  struct Family {
    Type type;
    std::string help;
    std::map<Labels, std::unique_ptr<Counter>> counters;
    std::map<Labels, std::unique_ptr<Gauge>> gauges;
    std::map<Labels, std::unique_ptr<Histogram>> histograms;
  };
  Family* FamilyFor(const std::string& name, const std::string& help, Type type) CFSNAV_REQUIRES(mu_);
  // The metric of `labels` in family `name`, made with `args` the first time.
  template <typename M, typename... Args>
  M* Get(const std::string& name, const std::string& help, Type type,
         std::map<Labels, std::unique_ptr<M>> Family::*metrics, const Labels& labels, Args&&... args);

  mutable Mutex mu_;
  std::map<std::string, Family> families_ CFSNAV_GUARDED_BY(mu_);
};

}  // namespace cfsnav::metrics
