#include "common/obs/observation_spec.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace cfsnav::obs {

std::size_t FrameBytes(int height, int width, int depth_bits) {
  return static_cast<std::size_t>(height) * static_cast<std::size_t>(width) * (depth_bits == 16 ? 2u : 1u);
}

ObservationSpec ObservationSpec::FromConfig(const config::CameraConfig& camera) {
  return {.frames = camera.frame_stack(),
          .height = camera.height(),
          .width = camera.width(),
          .depth_bits = camera.depth_bits()};
}

std::size_t ObservationSpec::Pixels() const {
  return static_cast<std::size_t>(height) * static_cast<std::size_t>(width);
}

std::size_t ObservationSpec::StackValues() const { return static_cast<std::size_t>(frames) * Pixels(); }

std::size_t ObservationSpec::FrameBytes() const { return obs::FrameBytes(height, width, depth_bits); }

void ObservationSpec::Encode(std::span<const float> normalised, std::span<uint8_t> bytes) const {
  assert(normalised.size() == Pixels() && bytes.size() == FrameBytes());
  const float top = static_cast<float>((1 << depth_bits) - 1);
  const auto level = [top](float v) { return std::lround(std::clamp(v, 0.0f, 1.0f) * top); };
  if (depth_bits == 16) {
    for (std::size_t p = 0; p < normalised.size(); ++p) {
      const auto v = static_cast<uint16_t>(level(normalised[p]));
      bytes[2 * p] = static_cast<uint8_t>(v & 0xff);
      bytes[2 * p + 1] = static_cast<uint8_t>(v >> 8);
    }
    return;
  }
  for (std::size_t p = 0; p < normalised.size(); ++p) bytes[p] = static_cast<uint8_t>(level(normalised[p]));
}

void ObservationSpec::Decode(std::span<const uint8_t> bytes, std::span<float> normalised) const {
  assert(normalised.size() == Pixels() && bytes.size() == FrameBytes());
  const float scale = 1.0f / static_cast<float>((1 << depth_bits) - 1);
  if (depth_bits == 16) {
    for (std::size_t p = 0; p < normalised.size(); ++p) {
      normalised[p] = static_cast<float>(bytes[2 * p] | (bytes[2 * p + 1] << 8)) * scale;
    }
    return;
  }
  for (std::size_t p = 0; p < normalised.size(); ++p) normalised[p] = static_cast<float>(bytes[p]) * scale;
}

}  // namespace cfsnav::obs
