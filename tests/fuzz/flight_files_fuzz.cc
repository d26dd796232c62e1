// Fuzzes what the policy library does with the files a user hands it: a raw policy file
// (ParseRawPolicy, then PolicyRuntime::Create and one decision) and an observation recording
// (ParseRecording). The first byte picks what the rest is:
//   0: a raw policy file as found on disk;
//   1: the JSON header of a raw file of the small config (its data and CRC made valid around it);
//   2: an observation recording as found on disk;
//   3: records after a valid recording header of the small config's camera.
// Properties: no crash, leak or hang; a policy that loads and acts gives finite commands.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "common/obs/observation_record.h"
#include "flight/policy_runtime.h"
#include "flight/raw_policy_file.h"
#include "tests/fuzz/small_config.h"
#include "tests/support/initialised_policy.h"
#include "tests/support/raw_policy_edit.h"

namespace {

using namespace cfsnav;

// The raw file of the small config's initialised policy.
const std::string& SmallRawFile() {
  static const std::string bytes = [] {
    auto runtime = flight::PolicyRuntime::Create(testing::InitialisedPolicy(fuzz::SmallConfig(), 1));
    if (!runtime.ok()) std::abort();
    return flight::RawPolicyBytes(**runtime);
  }();
  return bytes;
}

void FlyIfItLoads(const std::string& bytes) {
  auto parsed = flight::ParseRawPolicy(bytes, "fuzz.raw");
  if (!parsed.ok()) return;
  auto runtime = flight::PolicyRuntime::Create(*parsed);
  if (!runtime.ok()) return;
  const int depth = (*runtime)->depth_size();
  if (depth > (1 << 20)) return;  // a config the fuzzer grew: not worth the allocation
  std::vector<float> d(static_cast<std::size_t>(depth), 1.0f), goal(3, 1.0f), velocity(3, 0.0f), command(3);
  if (!(*runtime)->Act(1, d, goal, velocity, command).ok()) std::abort();
  for (float c : command) {
    if (!std::isfinite(c)) std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string_view rest(reinterpret_cast<const char*>(data) + 1, size - 1);
  switch (data[0] % 4) {
    case 0:
      FlyIfItLoads(std::string(rest));
      break;
    case 1:
      FlyIfItLoads(testing::RawWithHeader(SmallRawFile(), rest));
      break;
    case 2:
      (void)obs::ParseRecording(rest, "fuzz.obs");
      break;
    default: {
      obs::Recording header;
      header.header = {
          .frames = 2, .height = 16, .width = 16, .horizontal_fov_deg = 90, .min_range = 0.2, .max_range = 20};
      (void)obs::ParseRecording(obs::RecordingBytes(header) + std::string(rest), "fuzz.obs");
    }
  }
  return 0;
}
