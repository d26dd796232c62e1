// Where depth images come from: an interface with two implementations, the EGL renderer
// (actor/env/render, the fast one) and RayCastCameras (here: Bullet rays per pixel, the
// renderer's reference and baseline). Both follow obs::CameraModel exactly. AreaSampledCameras
// wraps either one rendering a finer image and keeps each pixel's nearest sample.
// Implementations are not thread-safe; one per swarm.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "actor/env/bullet_world.h"
#include "actor/env/geometry.h"
#include "common/obs/camera_model.h"
#include "common/util/status.h"

namespace cfsnav::actor::env {

struct CameraPose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw = 0;
  int uav = -1;  // the UAV carrying it: its own body is not seen
};

// The moving part of the world at the instant of rendering.
struct SwarmView {
  std::span<const CameraPose> cameras;
  std::span<const Eigen::Vector3d> uav_positions;
  std::span<const char> uav_visible;  // removed UAVs are not seen
  double uav_radius = 0.25;           // half the quadrotor's span
  std::span<const double> uav_yaws;   // headings (empty: all 0)
};

class DepthCameras {
 public:
  virtual ~DepthCameras() = default;
  // The static geometry changed (a new episode's obstacles).
  virtual Status SetStatics(const Geometry& statics) = 0;
  // Metric z-depth clipped to [min_range, max_range], camera after camera, row-major:
  // out[(i * H + v) * W + u]. out has cameras.size() * H * W entries.
  virtual Status Render(const SwarmView& view, std::span<float> out) = 0;
};

// One Bullet ray per pixel against the swarm's own world (which already holds the statics and
// the UAV positions; SetStatics has nothing to do).
class RayCastCameras : public DepthCameras {
 public:
  RayCastCameras(const BulletWorld* world, obs::CameraModel model);
  Status SetStatics(const Geometry&) override { return Status::Ok(); }
  Status Render(const SwarmView& view, std::span<float> out) override { return Render(view, out, {}); }
  // Also what each pixel's ray hit, in the same layout as out (hits: empty, or out's size).
  Status Render(const SwarmView& view, std::span<float> out, std::span<RayHit> hits);

 private:
  const BulletWorld* world_;
  obs::CameraModel model_;
  std::vector<Eigen::Vector3d> directions_;  // per pixel, camera frame, forward component 1
};

// Pixels that integrate over their area: `rays` renders model.RayModel() (samples_per_pixel
// times the resolution) and each pixel of `model` reports the minimum z-depth of its
// samples_per_pixel^2 samples, the nearest surface within it.
class AreaSampledCameras : public DepthCameras {
 public:
  AreaSampledCameras(std::unique_ptr<DepthCameras> rays, const obs::CameraModel& model);
  Status SetStatics(const Geometry& statics) override { return rays_->SetStatics(statics); }
  Status Render(const SwarmView& view, std::span<float> out) override;

 private:
  std::unique_ptr<DepthCameras> rays_;
  obs::CameraModel model_;
  std::vector<float> samples_;
};

}  // namespace cfsnav::actor::env
