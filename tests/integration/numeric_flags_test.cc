// Every binary's numeric flags refuse a value outside their range: one line on stderr naming
// the flag, the value and the range, exit 2, before any config is read or process started.
// (`cfsnav-launch --actors -3` used to run the config's 2 actors.)
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/processes.h"

namespace cfsnav::testing {
namespace {

using namespace std::chrono_literals;

struct BadFlag {
  std::string binary;
  std::vector<std::string> args;
  std::string message;
};

std::vector<BadFlag> BadFlags() {
  return {
      {"cfsnav-launch", {"--actors", "-3"}, "--actors = \"-3\": must be in [1, 256]"},
      {"cfsnav-launch", {"--actors", "0"}, "--actors = \"0\": must be in [1, 256]"},
      {"cfsnav-launch", {"--duration", "0"}, "--duration = \"0\": must be in [0.001, 1e+09]"},
      {"cfsnav-launch", {"--max-updates", "0"}, "--max-updates = \"0\": must be in [1, 1099511627776]"},
      {"cfsnav-launch", {"--max-restarts", "-1"}, "--max-restarts = \"-1\": must be in [0, 1000]"},
      {"cfsnav-launch", {"--stop-timeout", "0"}, "--stop-timeout = \"0\": must be in [0.1, 3600]"},
      {"cfsnav-actor", {"--actor-id", "65536"}, "--actor-id = \"65536\": must be in [0, 65535]"},
      {"cfsnav-actor", {"--max-steps", "-1"}, "--max-steps = \"-1\": must be in [0, 9223372036854775807]"},
      {"cfsnav-eval", {"--episodes", "0"}, "--episodes = \"0\": must be in [1, 1000000]"},
      {"cfsnav-eval", {"--seed", "-1"}, "--seed = \"-1\": must be in [0, 9223372036854775807]"},
      {"cfsnav-eval", {"--jobs", "0"}, "--jobs = \"0\": must be in [1, 1024]"},
      {"cfsnav-eval", {"--trajectories", "-1"}, "--trajectories = \"-1\": must be in [0, 1000000]"},
      {"cfsnav-eval", {"--record-observations", "-1"}, "--record-observations = \"-1\": must be in [0, 1000000]"},
      {"cfsnav-export", {"--batch", "-1"}, "--batch = \"-1\": must be in [0, 4096]"},
      {"cfsnav-bench-policy", {"--iterations", "1"}, "--iterations = \"1\": must be in [5, 1000000]"},
      {"cfsnav-bench-policy", {"--uavs", "1,0"}, "--uavs = \"1,0\": item 2 (\"0\") must be in [1, 1024]"},
      {"cfsnav-scene", {"--episode-seed", "-2"}, "--episode-seed = \"-2\": must be in [0, 9223372036854775807]"},
      {"cfsnav-perception", {"--placements", "0"}, "--placements = \"0\": must be in [1, 1024]"},
      {"cfsnav-perception", {"--distances", "2,x"}, "--distances = \"2,x\": item 2 (\"x\") expected a finite number"},
      {"cfsnav-bench-learner", {"--steps", "1"}, "--steps = \"1\": must be in [2, 100000]"},
      {"cfsnav-bench-learner", {"--threads", "0"}, "--threads = \"0\": must be in [1, 256]"},
      {"cfsnav-causal-check", {"--seeds", "0"}, "--seeds = \"0\": must be in [1, 1000]"},
      {"cfsnav-causal-check", {"--updates", "0"}, "--updates = \"0\": must be in [1, 10000000]"},
      {"cfsnav-bench-transport", {"--seconds", "1"}, "--seconds = \"1\": must be in [3, 3600]"},
      {"cfsnav-bench-transport", {"--versions", "2"}, "--versions = \"2\": must be in [3, 100000]"},
      {"cfsnav-bench-transport", {"--latency-actors", "0"}, "--latency-actors = \"0\": must be in [1, 64]"},
      {"cfsnav-bench-transport", {"--publish-as", "-1"}, "--publish-as = \"-1\": must be in [0, 1024]"},
      {"cfsnav-bench-transport",
       {"--publishers", "1,17"},
       "--publishers = \"1,17\": item 2 (\"17\") must be in [1, 16]"},
      {"cfsnav-bench-transport", {"--domain", "231"}, "--domain = \"231\": must be in [0, 230]"},
      {"cfsnav-bench-train", {"--actors", "1,0"}, "--actors = \"1,0\": item 2 (\"0\") must be in [1, 64]"},
      {"cfsnav-bench-train", {"--target", "1.5"}, "--target = \"1.5\": must be in [0.01, 1]"},
      {"cfsnav-bench-train", {"--precisions", "fp16"}, "--precisions: 'fp16' is neither bf16 nor fp32"},
  };
}

TEST(NumericFlagsTest, EveryBinaryRefusesAnOutOfRangeValueInOneLineWithExit2) {
  const std::filesystem::path dir = FreshTempDir("cfsnav_numeric_flags_");
  int k = 0;
  for (const BadFlag& bad : BadFlags()) {
    const std::filesystem::path log = dir / (std::to_string(k++) + ".log");
    const pid_t pid = Spawn(bad.binary, bad.args, log);
    ASSERT_GT(pid, 0) << bad.binary;
    EXPECT_EQ(WaitExit(pid, 60s), 2) << bad.binary << " " << bad.args[0] << "\n" << ReadFile(log);
    EXPECT_EQ(ReadFile(log), bad.message + "\n") << bad.binary;
  }
  if (!HasFailure()) std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cfsnav::testing
