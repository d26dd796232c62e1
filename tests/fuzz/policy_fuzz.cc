// Fuzzes what an actor does with a policy sample from the network: the wire struct as Cyclone
// hands it over, PolicyTopic::FromWire, CheckPolicySuccession against an in-use policy the input
// also chooses, CheckPolicy, then Policy::LoadFlat, as ActorLoop does.
// The input chooses every header field, the number and the values of the parameters (NaN and
// infinities included); it may choose the right fingerprint, size and CRC, so that the checks
// after them are reached too (a sender holding the right architecture, e.g. a compromised one).
// Properties: no crash, leak, hang or signed overflow; a policy that is accepted has only finite
// parameters; a succession accepted is a newer version or a later learner.
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include "common/dds/topic_codecs.h"
#include "common/dds/wire.h"
#include "common/nn/parameter.h"
#include "common/policy/policy.h"
#include "common/util/crc32.h"
#include "tests/fuzz/small_config.h"

namespace {

struct Fixture {
  Fixture() {
    policy =
        std::make_unique<cfsnav::policy::Policy>(cfsnav::policy::PolicySpecFromConfig(cfsnav::fuzz::SmallConfig()));
    cfsnav::nn::ParameterList params = policy->Parameters();
    fingerprint = cfsnav::nn::Fingerprint(params);
    cfsnav::nn::FlattenValues(params, &good);
  }
  std::unique_ptr<cfsnav::policy::Policy> policy;
  uint64_t fingerprint = 0;
  std::vector<float> good;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  static Fixture* fixture = new Fixture();
  FuzzedDataProvider in(data, size);
  cfsnav_msg_PolicyParameters wire{};
  wire.schema_version = in.ConsumeBool() ? cfsnav::dds::kSchemaVersion : in.ConsumeIntegral<uint32_t>();
  wire.version = in.ConsumeIntegral<uint64_t>();
  wire.learner_step = in.ConsumeIntegral<uint64_t>();
  wire.fingerprint = in.ConsumeBool() ? fixture->fingerprint : in.ConsumeIntegral<uint64_t>();
  const bool right_size = in.ConsumeBool(), right_crc = in.ConsumeBool();
  wire.published_unix_ns = in.ConsumeIntegral<int64_t>();
  wire.incarnation = in.ConsumeIntegral<uint64_t>();
  wire.incarnation_started_unix_ns = in.ConsumeIntegral<int64_t>();
  cfsnav::dds::PolicyInUse in_use;
  in_use.incarnation = {in.ConsumeIntegral<uint64_t>(), in.ConsumeIntegral<int64_t>()};
  in_use.version = in.ConsumeIntegral<uint64_t>();
  in_use.taken_unix_ns = in.ConsumeIntegral<int64_t>();
  const int64_t now = in.ConsumeIntegral<int64_t>();
  const std::size_t n =
      right_size ? fixture->good.size() : in.ConsumeIntegralInRange<std::size_t>(0, 2 * fixture->good.size());
  // Parameters: the good ones with some replaced by the input's floats (any bit pattern).
  std::vector<float> values(fixture->good.begin(), fixture->good.begin() + std::min(n, fixture->good.size()));
  values.resize(n, 0.0f);
  while (in.remaining_bytes() >= 8) {
    const std::size_t at = in.ConsumeIntegralInRange<std::size_t>(0, n == 0 ? 0 : n - 1);
    const uint32_t bits = in.ConsumeIntegral<uint32_t>();
    if (n > 0) std::memcpy(&values[at], &bits, sizeof bits);
  }
  wire.crc32 = right_crc ? cfsnav::Crc32Of<float>(values) : in.ConsumeIntegral<uint32_t>();
  wire.data._buffer = values.empty() ? nullptr : values.data();
  wire.data._length = wire.data._maximum = static_cast<uint32_t>(values.size());

  cfsnav::dds::PolicyTopic codec;
  const cfsnav::dds::PolicyMsg msg = codec.FromWire(wire);
  if (cfsnav::dds::CheckPolicySuccession(msg, in_use, 100, now).ok() && in_use.incarnation.id != 0) {
    // Taken only as a newer version of the same learner, or from a learner started later.
    if (msg.incarnation == in_use.incarnation.id
            ? msg.version <= in_use.version
            : msg.incarnation_started_unix_ns <= in_use.incarnation.started_unix_ns)
      std::abort();
  }
  if (!cfsnav::dds::CheckPolicy(msg, fixture->fingerprint, fixture->good.size()).ok()) return 0;
  if (!fixture->policy->LoadFlat(msg.data, msg.fingerprint, static_cast<int64_t>(msg.learner_step)).ok()) return 0;
  for (float v : msg.data) {
    if (!std::isfinite(v)) std::abort();  // an actor would act on NaN weights
  }
  return 0;
}
