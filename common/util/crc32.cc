#include "common/util/crc32.h"

#include <zlib.h>

#include <algorithm>
#include <limits>

namespace cfsnav {

uint32_t Crc32(std::span<const std::byte> bytes, uint32_t previous) {
  // zlib's crc32 takes a uInt length; feed it in chunks so that spans above 4 GiB stay correct.
  uLong crc = previous;
  const auto* data = reinterpret_cast<const Bytef*>(bytes.data());
  std::size_t left = bytes.size();
  while (left > 0) {
    const auto chunk = static_cast<uInt>(std::min<std::size_t>(left, std::numeric_limits<uInt>::max()));
    crc = crc32(crc, data, chunk);
    data += chunk;
    left -= chunk;
  }
  return static_cast<uint32_t>(crc);
}

}  // namespace cfsnav
