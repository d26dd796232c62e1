#include "actor/env/camera_model.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cfsnav::actor::env {

CameraModel CameraModel::FromConfig(const config::CameraConfig& c) {
  CameraModel m;
  m.width = c.width();
  m.height = c.height();
  m.horizontal_fov = c.horizontal_fov_deg() * std::numbers::pi / 180.0;
  m.min_range = c.min_range();
  m.max_range = c.max_range();
  m.noise_stddev = c.noise_stddev();
  m.depth_bits = c.depth_bits();
  return m;
}

double CameraModel::focal_px() const { return 0.5 * width / std::tan(0.5 * horizontal_fov); }

double CameraModel::vertical_fov() const { return 2.0 * std::atan(0.5 * height / focal_px()); }

Eigen::Vector3d CameraModel::PixelDirection(int u, int v) const {
  const double f = focal_px();
  return {1.0, -((u + 0.5) - 0.5 * width) / f, -((v + 0.5) - 0.5 * height) / f};
}

float CameraModel::Normalise(double depth) const {
  return static_cast<float>(std::clamp((depth - min_range) / (max_range - min_range), 0.0, 1.0));
}

double CameraModel::Metric(float normalised) const { return min_range + normalised * (max_range - min_range); }

void QuantiseDepth(std::span<const float> normalised, int bits, std::span<uint16_t> out) {
  const float top = static_cast<float>((1 << bits) - 1);
  for (std::size_t i = 0; i < normalised.size(); ++i) {
    out[i] = static_cast<uint16_t>(std::lround(std::clamp(normalised[i], 0.0f, 1.0f) * top));
  }
}

void QuantiseDepth8(std::span<const float> normalised, std::span<uint8_t> out) {
  for (std::size_t i = 0; i < normalised.size(); ++i) {
    out[i] = static_cast<uint8_t>(std::lround(std::clamp(normalised[i], 0.0f, 1.0f) * 255.0f));
  }
}

}  // namespace cfsnav::actor::env
