// CRC-32 (IEEE 802.3, the polynomial of zlib, PNG and gzip) over byte ranges: the integrity check
// carried by policy samples and checkpoints. Pure functions; thread-safe.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace cfsnav {

// CRC of `bytes`, continuing from `previous` (the CRC of what came before; 0 to start).
uint32_t Crc32(std::span<const std::byte> bytes, uint32_t previous = 0);

template <typename T>
uint32_t Crc32Of(std::span<const T> values, uint32_t previous = 0) {
  return Crc32(std::as_bytes(values), previous);
}

}  // namespace cfsnav
