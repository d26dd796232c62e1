#include "common/util/crc32.h"

#include <string_view>
#include <vector>

#include <gtest/gtest.h>

namespace cfsnav {
namespace {

std::span<const std::byte> Bytes(std::string_view s) { return std::as_bytes(std::span(s.data(), s.size())); }

TEST(Crc32Test, MatchesTheStandardCheckValue) {
  // The CRC-32/ISO-HDLC check value of "123456789".
  EXPECT_EQ(Crc32(Bytes("123456789")), 0xCBF43926u);
  EXPECT_EQ(Crc32(Bytes("")), 0u);
}

TEST(Crc32Test, ContinuesAcrossChunks) {
  const std::string_view all = "the quick brown fox jumps over the lazy dog";
  const uint32_t whole = Crc32(Bytes(all));
  for (std::size_t cut = 0; cut <= all.size(); ++cut) {
    EXPECT_EQ(Crc32(Bytes(all.substr(cut)), Crc32(Bytes(all.substr(0, cut)))), whole) << cut;
  }
}

TEST(Crc32Test, DetectsASingleFlippedBitInFloats) {
  std::vector<float> values(1000);
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = 0.001f * static_cast<float>(i);
  const uint32_t before = Crc32Of<float>(values);
  auto* raw = reinterpret_cast<unsigned char*>(values.data());
  raw[1234] ^= 0x10;
  EXPECT_NE(Crc32Of<float>(values), before);
}

}  // namespace
}  // namespace cfsnav
