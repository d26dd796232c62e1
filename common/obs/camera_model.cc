#include "common/obs/camera_model.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/obs/observation_spec.h"

namespace cfsnav::obs {

CameraModel CameraModel::FromConfig(const config::CameraConfig& c) {
  const obs::ObservationSpec frame = obs::ObservationSpec::FromConfig(c);
  CameraModel m;
  m.width = frame.width;
  m.height = frame.height;
  m.horizontal_fov = c.horizontal_fov_deg() * std::numbers::pi / 180.0;
  m.min_range = c.min_range();
  m.max_range = c.max_range();
  m.noise_stddev = c.noise_stddev();
  m.samples_per_pixel = c.samples_per_pixel();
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

CameraModel CameraModel::RayModel() const {
  CameraModel m = *this;
  m.width = width * samples_per_pixel;
  m.height = height * samples_per_pixel;
  m.samples_per_pixel = 1;
  return m;
}

}  // namespace cfsnav::obs
