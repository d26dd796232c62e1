#include "common/util/decimal.h"

#include <charconv>
#include <cmath>

namespace cfsnav {

std::string ShortestDecimal(double v) {
  if (!std::isfinite(v)) return "null";
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  return ec == std::errc() ? std::string(buffer, end) : "null";
}

}  // namespace cfsnav
