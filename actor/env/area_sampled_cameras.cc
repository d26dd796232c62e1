#include <algorithm>

#include "actor/env/depth_cameras.h"

namespace cfsnav::actor::env {

AreaSampledCameras::AreaSampledCameras(std::unique_ptr<DepthCameras> rays, const obs::CameraModel& model)
    : rays_(std::move(rays)), model_(model) {}

Status AreaSampledCameras::Render(const SwarmView& view, std::span<float> out) {
  const int k = model_.samples_per_pixel, w = model_.width, h = model_.height;
  const std::size_t pixels = static_cast<std::size_t>(w) * h, samples = pixels * k * k;
  if (out.size() != view.cameras.size() * pixels) {
    return InvalidArgument("AreaSampledCameras::Render: output holds " + std::to_string(out.size()) + " values, need " +
                           std::to_string(view.cameras.size() * pixels));
  }
  samples_.resize(view.cameras.size() * samples);
  CFSNAV_RETURN_IF_ERROR(rays_->Render(view, samples_));
  const int fine_w = w * k;
  for (std::size_t c = 0; c < view.cameras.size(); ++c) {
    const float* fine = &samples_[c * samples];
    float* coarse = &out[c * pixels];
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        float nearest = fine[(v * k) * fine_w + u * k];
        for (int dv = 0; dv < k; ++dv) {
          const float* row = fine + (v * k + dv) * fine_w + u * k;
          nearest = std::min(nearest, *std::min_element(row, row + k));
        }
        coarse[v * w + u] = nearest;
      }
    }
  }
  return Status::Ok();
}

}  // namespace cfsnav::actor::env
