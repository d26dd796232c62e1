#include "actor/env/uav_coverage.h"

#include <algorithm>
#include <cstdio>
#include <numbers>
#include <random>

#include "actor/env/quadrotor.h"

namespace cfsnav::actor::env {

Expected<std::vector<UavCoverage>> MeasureUavCoverage(const config::Config& config, std::span<const double> distances,
                                                      int placements, const CameraFactory& cameras) {
  if (placements < 1) return InvalidArgument("placements = " + std::to_string(placements) + ": must be at least 1");
  const SwarmSpec spec = SwarmSpec::FromConfig(config, config.seed());
  const obs::CameraModel& camera = spec.camera;
  const double span = 2.0 * spec.uav_radius, height = kQuadrotorHeightPerSpan * span;
  const Geometry ground = {{PrimitiveKind::kBox, PrimitiveRole::kGround, {0, 0, -0.5}, {400, 400, 1}, 0}};
  BulletWorld world(ground, 2, spec.uav_radius);
  CFSNAV_ASSIGN_OR_RETURN(std::unique_ptr<DepthCameras> depth, MakeCameras(camera, cameras, &world));
  CFSNAV_RETURN_IF_ERROR(depth->SetStatics(ground));
  const std::size_t pixels = static_cast<std::size_t>(camera.width) * camera.height;
  std::vector<float> with(pixels), without(pixels);
  const Eigen::Vector3d eye(0, 0, 2);
  std::mt19937_64 rng(config.seed());
  std::uniform_real_distribution<double> yaw(-std::numbers::pi, std::numbers::pi);
  std::vector<UavCoverage> out;
  for (const double d : distances) {
    if (!(d > camera.min_range && d < camera.max_range)) {
      char message[160];
      std::snprintf(message, sizeof message, "distance %g m: must be inside the camera's range (%g, %g m)", d,
                    camera.min_range, camera.max_range);
      return InvalidArgument(message);
    }
    UavCoverage c;
    c.distance = d;
    c.projected_height_px = camera.focal_px() * height / d;
    c.projected_span_px = camera.focal_px() * span / d;
    c.min_pixels = static_cast<int>(pixels);
    const double pixel_height_m = d / camera.focal_px();
    int seen = 0;
    double total = 0;
    for (int k = 0; k < placements; ++k) {
      // Heights spread over one pixel, centred on the optical axis.
      const Eigen::Vector3d other = eye + Eigen::Vector3d(d, 0, ((k + 0.5) / placements - 0.5) * pixel_height_m);
      const double other_yaw = yaw(rng);
      const std::vector<CameraPose> poses = {{eye, 0.0, 0}};
      const std::vector<Eigen::Vector3d> positions = {eye, other};
      const std::vector<double> yaws = {0.0, other_yaw};
      world.SetUavPose(0, eye, 0.0);
      world.SetUavPose(1, other, other_yaw);
      for (const bool present : {true, false}) {
        world.SetUavEnabled(1, present);
        const std::vector<char> visible = {1, static_cast<char>(present)};
        CFSNAV_RETURN_IF_ERROR(
            depth->Render({poses, positions, visible, spec.uav_radius, yaws}, present ? with : without));
      }
      int covered = 0;
      for (std::size_t p = 0; p < pixels; ++p) covered += with[p] < without[p] - 1e-3f;
      total += covered;
      seen += covered > 0;
      c.min_pixels = std::min(c.min_pixels, covered);
      c.max_pixels = std::max(c.max_pixels, covered);
    }
    c.mean_pixels = total / placements;
    c.seen_fraction = static_cast<double>(seen) / placements;
    out.push_back(c);
  }
  return out;
}

}  // namespace cfsnav::actor::env
