// The raw policy file: what it holds flies exactly as the checkpoint it came from, and every
// kind of damage is refused with the field named.
#include "flight/raw_policy_file.h"

#include <cstring>

#include <gtest/gtest.h>

#include "common/util/crc32.h"
#include "tests/support/initialised_policy.h"
#include "tests/support/raw_policy_edit.h"

namespace cfsnav::flight {
namespace {

using testing::InitialisedPolicy;
using testing::RawHeaderOf;
using testing::RawWithHeader;
using testing::RepoConfig;

std::string QuickStartBytes() {
  auto r = PolicyRuntime::Create(InitialisedPolicy(RepoConfig("quickstart.pbtxt"), 4));
  EXPECT_TRUE(r.ok());
  return RawPolicyBytes(**r);
}

TEST(RawPolicyFileTest, ARawFileFliesExactlyAsItsCheckpoint) {
  const config::Config config = RepoConfig("quickstart.pbtxt");
  auto original = PolicyRuntime::Create(InitialisedPolicy(config, 4));
  ASSERT_TRUE(original.ok());
  const std::string bytes = RawPolicyBytes(**original);
  ASSERT_TRUE(IsRawPolicyFile(bytes));
  auto parsed = ParseRawPolicy(bytes, "policy.raw");
  ASSERT_TRUE(parsed.ok()) << parsed.status().message();
  EXPECT_EQ(parsed->updates, 1234);
  EXPECT_EQ(parsed->crc32, 0x1234abcdu);
  EXPECT_EQ(parsed->fingerprint, (*original)->source().fingerprint);
  EXPECT_EQ(parsed->policy, (*original)->source().policy);
  auto again = PolicyRuntime::Create(*parsed);
  ASSERT_TRUE(again.ok()) << again.status().message();
  const testing::Observations o = testing::RandomObservations(config, 3, 8);
  std::vector<float> a(9), b(9);
  ASSERT_TRUE((*original)->Act(3, o.depth, o.goal, o.velocity, a).ok());
  ASSERT_TRUE((*again)->Act(3, o.depth, o.goal, o.velocity, b).ok());
  EXPECT_EQ(a, b);
  // The header lists every tensor with its offset, for a loader that reads no protobuf.
  const std::string header = RawHeaderOf(bytes);
  EXPECT_NE(header.find("\"encoder.conv0.weight\""), std::string::npos);
  EXPECT_NE(header.find("\"cfsnav.camera.max_range_m\""), std::string::npos);
}

TEST(RawPolicyFileTest, DamageIsRefusedWithWhatIsWrong) {
  const std::string bytes = QuickStartBytes();
  const auto refused = [](const std::string& b, const std::string& what) {
    const auto r = ParseRawPolicy(b, "p.raw");
    ASSERT_FALSE(r.ok()) << what;
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(r.status().message().find(what), std::string::npos) << r.status().message();
    EXPECT_EQ(r.status().message().find('\n'), std::string::npos);
  };
  refused("CFSNVOBS" + bytes.substr(8), "no \"CFSNVRAW\" magic");
  refused(bytes.substr(0, 10), "truncated");
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x10;
  refused(flipped, "CRC mismatch");
  refused(bytes.substr(0, bytes.size() - 8), "CRC mismatch");
  const std::string header = RawHeaderOf(bytes);
  const auto replaced = [&](const std::string& from, const std::string& to) {
    std::string h = header;
    const auto at = h.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return RawWithHeader(bytes, h.replace(at, from.size(), to));
  };
  refused(RawWithHeader(bytes, "{not json"), "header is not JSON");
  refused(replaced("\"version\":1", "\"version\":2"), "\"version\" is 2");
  refused(replaced("\"format\":\"cfsnav-policy-raw\"", "\"format\":\"x\""), "\"format\"");
  refused(replaced("\"cfsnav.fingerprint\":\"", "\"cfsnav.fingerprint\":\"zz"), "metadata \"cfsnav.fingerprint\"");
  refused(replaced("\"cfsnav.updates\":\"1234\"", "\"cfsnav.updates\":\"-5\""),
          "metadata \"cfsnav.updates\" is \"-5\"");
  refused(replaced("\"offset\":0", "\"offset\":3"), "must tile the data");
  refused(replaced("\"cols\":", "\"cols\":4611686018427387904,\"x\":"), "must tile the data");
  refused(replaced("\"version\":1", "\"version\":\"1\""), "header: ");
}

TEST(RawPolicyFileTest, ANonFiniteValueIsRefused) {
  std::string bytes = QuickStartBytes();
  uint32_t length;
  std::memcpy(&length, bytes.data() + 8, 4);
  const std::size_t data_at = (12 + length + 3) / 4 * 4;
  const float nan = std::nanf("");
  std::memcpy(&bytes[data_at + 4 * 5], &nan, 4);
  const uint32_t crc = Crc32(std::as_bytes(std::span(bytes.data(), bytes.size() - 4)));
  std::memcpy(&bytes[bytes.size() - 4], &crc, 4);
  const auto r = ParseRawPolicy(bytes, "p.raw");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("value 5 is not finite"), std::string::npos) << r.status().message();
}

}  // namespace
}  // namespace cfsnav::flight
