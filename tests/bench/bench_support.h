// What every cfsnav benchmark binary shares: splitting its own flags from Google Benchmark's,
// and a console reporter that keeps each run's time and counters for the closing summary.
#pragma once

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

namespace cfsnav::bench {

// --benchmark_* arguments go to Google Benchmark (with the program name first), the rest to us.
struct SplitArgs {
  std::vector<std::string> ours;
  std::vector<char*> theirs;
};

inline SplitArgs SplitBenchmarkFlags(int argc, char** argv) {
  SplitArgs out;
  out.theirs.push_back(argv[0]);
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]).rfind("--benchmark_", 0) == 0) {
      out.theirs.push_back(argv[i]);
    } else {
      out.ours.emplace_back(argv[i]);
    }
  }
  return out;
}

class CapturingReporter : public benchmark::ConsoleReporter {
 public:
  struct Result {
    double time = 0;  // real time per iteration, in the benchmark's unit
    std::map<std::string, double> counters;
  };

  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& r : runs) {
      Result& out = results_[r.benchmark_name()];
      out.time = r.GetAdjustedRealTime();
      for (const auto& [k, v] : r.counters) out.counters[k] = v.value;
    }
    ConsoleReporter::ReportRuns(runs);
  }

  // The first run whose name starts with `prefix` (names carry suffixes such as "/real_time"),
  // or null when it did not run (filtered out).
  const Result* Find(const std::string& prefix) const {
    for (const auto& [name, r] : results_) {
      if (name.rfind(prefix, 0) == 0) return &r;
    }
    return nullptr;
  }
  // Its counter, or 0 when absent.
  double Counter(const std::string& prefix, const std::string& counter) const {
    return CounterOf(Find(prefix), counter);
  }
  // The median over a benchmark's repetitions (Google Benchmark's "_median" aggregate), or
  // its only run when it ran once.
  const Result* Median(const std::string& prefix) const {
    for (const auto& [name, r] : results_) {
      if (name.rfind(prefix, 0) == 0 && name.ends_with("_median")) return &r;
    }
    return Find(prefix);
  }
  double MedianCounter(const std::string& prefix, const std::string& counter) const {
    return CounterOf(Median(prefix), counter);
  }

 private:
  static double CounterOf(const Result* r, const std::string& counter) {
    if (r == nullptr) return 0;
    const auto it = r->counters.find(counter);
    return it == r->counters.end() ? 0 : it->second;
  }

  std::map<std::string, Result> results_;
};

}  // namespace cfsnav::bench
