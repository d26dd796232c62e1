// cfsnav-bench-policy: how long libcfsnav_policy takes per decision: p50 and p99 of one
// decision for a swarm of N UAVs, in float32 and bf16 (where the CPU computes bf16 natively; else
// the row says float32 fallback). It times flight::PolicyRuntime::Act, what cfsnav_policy_act()
// calls after its NULL checks: linking the shared library beside cfsnav's static protobuf types
// would register them twice (include/cfsnav/cfsnav_policy.h).
//
//   build/bin/cfsnav-bench-policy [--policy FILE|RUN] [--config C] [--uavs 1,8,14]
//       [--iterations 300] [--out DIR]
// Without --policy it times the networks of --config (default configs/quickstart.pbtxt) with
// initialised weights: the cost is the architecture's, not the weights'. Observations are random depths in the camera's
// range. Prints the table and writes DIR/policy_latency.md. Run it on a quiet machine; it uses one thread
// (actor.num_threads).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "common/config/config_loader.h"
#include "common/nn/tensor.h"
#include "common/util/flags.h"
#include "flight/policy_runtime.h"
#include "tests/support/initialised_policy.h"

namespace {

using namespace cfsnav;

double Quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * (v.size() - 1) + 0.5)];
}

}  // namespace

int main(int argc, char** argv) {
  FlagParser flags("cfsnav-bench-policy", "libcfsnav_policy's latency per decision (p50, p99), float32 and bf16.");
  std::string policy_path, config_path = "configs/quickstart.pbtxt", out = "runs/bench-policy";
  std::vector<int64_t> uav_counts = {1, 8, 14};
  int64_t iterations = 300;
  flags.AddString("policy", &policy_path,
                  "a checkpoint, run directory or raw file (default: --config's networks, initialised)");
  flags.AddString("config", &config_path, "the networks to time without --policy (default configs/quickstart.pbtxt)");
  flags.AddIntList("uavs", &uav_counts, {1, 1024}, "swarm sizes (default 1,8,14)");
  flags.AddInt("iterations", &iterations, {5, 1000000}, "decisions timed per row (default 300)");
  flags.AddString("out", &out, "output directory (default runs/bench-policy)");
  const Status parsed = flags.Parse(argc, argv);
  const auto fail = [](const std::string& m) { return std::cerr << m << "\n", 2; };
  if (!parsed.ok()) return fail(parsed.message());
  if (flags.help_requested()) return std::cout << flags.Usage(), 0;
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) return fail("--out = " + out + ": " + ec.message());
  Expected<std::unique_ptr<flight::PolicyRuntime>> runtime = NotFound("");
  if (policy_path.empty()) {
    auto config = LoadConfigFile(config_path);
    if (!config.ok()) return fail(config.status().message());
    runtime = flight::PolicyRuntime::Create(testing::InitialisedPolicy(*config, 1));
    policy_path = config_path + " (initialised)";
  } else {
    runtime = flight::PolicyRuntime::Open(policy_path);
  }
  if (!runtime.ok()) return fail(runtime.status().message());
  flight::PolicyRuntime& policy = **runtime;
  nn::SetThreads(policy.source().config.actor().num_threads());
  const flight::ObservationShape camera = policy.shape();
  const int depth = policy.depth_size();

  std::ostringstream table;
  table << "policy " << policy_path << ", depth " << camera.frames << "x" << camera.height << "x" << camera.width
        << ", " << iterations << " decisions per row\n\n"
        << "| precision | UAVs | p50 ms per decision | p99 ms per decision | p50 ms per UAV |\n"
        << "|---|---|---|---|---|\n";
  for (const nn::Precision precision : {nn::Precision::kFp32, nn::Precision::kBf16}) {
    const nn::PrecisionChoice choice = policy.SetPrecision(precision);
    const std::string name = precision == nn::Precision::kFp32          ? "float32"
                             : choice.precision == nn::Precision::kBf16 ? "bf16"
                                                                        : "bf16 asked: float32 fallback";
    for (const int64_t n : uav_counts) {
      std::mt19937_64 rng(static_cast<uint64_t>(n));
      std::uniform_real_distribution<float> d(static_cast<float>(camera.min_range),
                                              static_cast<float>(camera.max_range));
      std::vector<float> depths(static_cast<std::size_t>(n * depth)), goal(3 * n), velocity(3 * n, 0.5f),
          command(3 * n);
      for (float& v : depths) v = d(rng);
      for (float& v : goal) v = d(rng);
      std::vector<double> ms;
      for (int64_t i = -3; i < iterations; ++i) {  // three warm-up decisions
        const auto start = std::chrono::steady_clock::now();
        const Status acted = policy.Act(static_cast<int>(n), depths, goal, velocity, command);
        if (!acted.ok()) return fail(acted.message());
        const double elapsed =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        if (i >= 0) ms.push_back(elapsed);
      }
      char row[200];
      std::snprintf(row, sizeof(row), "| %s | %lld | %.3f | %.3f | %.3f |\n", name.c_str(), static_cast<long long>(n),
                    Quantile(ms, 0.5), Quantile(ms, 0.99), Quantile(ms, 0.5) / static_cast<double>(n));
      table << row;
      std::cerr << row << std::flush;
    }
  }
  std::cout << table.str();
  std::ofstream((std::filesystem::path(out) / "policy_latency.md").string()) << table.str();
  return 0;
}
