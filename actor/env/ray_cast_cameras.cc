#include <algorithm>
#include <cmath>

#include "actor/env/bullet_world.h"
#include "actor/env/depth_cameras.h"

namespace cfsnav::actor::env {

RayCastCameras::RayCastCameras(const BulletWorld* world, obs::CameraModel model) : world_(world), model_(model) {
  directions_.reserve(static_cast<std::size_t>(model.width) * model.height);
  for (int v = 0; v < model.height; ++v) {
    for (int u = 0; u < model.width; ++u) directions_.push_back(model.PixelDirection(u, v));
  }
}

Status RayCastCameras::Render(const SwarmView& view, std::span<float> out, std::span<RayHit> hits) {
  const std::size_t pixels = directions_.size();
  if (out.size() != view.cameras.size() * pixels) {
    return InvalidArgument("RayCastCameras::Render: output holds " + std::to_string(out.size()) + " values, need " +
                           std::to_string(view.cameras.size() * pixels));
  }
  if (!hits.empty() && hits.size() != out.size()) {
    return InvalidArgument("RayCastCameras::Render: " + std::to_string(hits.size()) + " hits for " +
                           std::to_string(out.size()) + " pixels");
  }
  for (std::size_t i = 0; i < view.cameras.size(); ++i) {
    const CameraPose& cam = view.cameras[i];
    const double c = std::cos(cam.yaw), s = std::sin(cam.yaw);
    for (std::size_t p = 0; p < pixels; ++p) {
      const Eigen::Vector3d& d = directions_[p];
      // A ray of forward extent max_range: hit fraction t means z-depth t * max_range.
      const Eigen::Vector3d world_dir(c * d.x() - s * d.y(), s * d.x() + c * d.y(), d.z());
      const RayHit hit = world_->CastRay(cam.position, cam.position + model_.max_range * world_dir, cam.uav);
      out[i * pixels + p] =
          static_cast<float>(std::clamp(hit.fraction * model_.max_range, model_.min_range, model_.max_range));
      if (!hits.empty()) hits[i * pixels + p] = hit;
    }
  }
  return Status::Ok();
}

}  // namespace cfsnav::actor::env
