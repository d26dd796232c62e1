// Edits of a raw policy file (flight/raw_policy_file.h) for the tests and the fuzzer: its JSON
// header, and the file with another header, its data kept and its CRC made right again.
// Test-only; pure functions.
#pragma once

#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>

#include "common/util/crc32.h"

namespace cfsnav::testing {

inline std::string RawHeaderOf(const std::string& raw) {
  uint32_t length;
  std::memcpy(&length, raw.data() + 8, 4);
  return raw.substr(12, length);
}

inline std::string RawWithHeader(const std::string& raw, std::string_view header) {
  uint32_t length;
  std::memcpy(&length, raw.data() + 8, 4);
  const std::size_t data_at = (12 + length + 3) / 4 * 4;
  std::string out = raw.substr(0, 8);
  const uint32_t n = static_cast<uint32_t>(header.size());
  out.append(reinterpret_cast<const char*>(&n), 4);
  out += header;
  out.append((4 - out.size() % 4) % 4, '\0');
  out += raw.substr(data_at, raw.size() - 4 - data_at);
  const uint32_t crc = Crc32(std::as_bytes(std::span(out.data(), out.size())));
  out.append(reinterpret_cast<const char*>(&crc), 4);
  return out;
}

}  // namespace cfsnav::testing
