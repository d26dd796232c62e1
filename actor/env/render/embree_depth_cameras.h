// EmbreeDepthCameras: every UAV's front depth camera by ray casting with Embree (Intel's CPU
// ray tracer, Debian's libembree 3.13, AVX-512 kernels where the CPU has them), one primary ray
// per pixel in packets of 16 (4 x 4 pixel tiles). A depth image of 48-84 px is a few thousand
// coherent rays, cheaper to trace than to rasterise through a general GL pipeline on the CPU.
//
// Scenes: the statics (ground, terrain, scenery, obstacles) as one triangle mesh built once
// per SetStatics; the quadrotor body as one mesh, instanced per UAV and moved every Render; a
// top-level scene of those instances. A camera's rays carry a mask without its own UAV's
// instance (Embree's ray masks), and a filter on the quadrotor mesh rejects any hit inside the
// camera's own instance that a mask cannot leave out (past 31 UAVs). The meshes are
// meshes.h's fine level (24 segments around curved shapes, within 0.43 % of their radius of
// Bullet's exact shapes) and the terrain's own triangles (Terrain::Tiles), the same surfaces
// the EGL renderer draws and Bullet collides with. Depth is the ray parameter along a
// direction of forward component 1: z-depth, as obs::CameraModel defines it.
// Owns its Embree device and scenes. Not thread-safe: one per swarm, used from one thread.
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "actor/env/depth_cameras.h"

namespace cfsnav::actor::env::render {

class EmbreeDepthCameras : public env::DepthCameras {
 public:
  static Expected<std::unique_ptr<EmbreeDepthCameras>> Create(const obs::CameraModel& model);
  ~EmbreeDepthCameras() override;
  EmbreeDepthCameras(const EmbreeDepthCameras&) = delete;
  EmbreeDepthCameras& operator=(const EmbreeDepthCameras&) = delete;

  Status SetStatics(const env::Geometry& statics) override;
  Status Render(const env::SwarmView& view, std::span<float> out) override;

  // "Embree 3.13.5, 16-wide packets" (what traced the rays).
  const std::string& description() const { return description_; }

  struct Handles;  // the Embree objects (rtcore.h stays out of this header)

 private:
  explicit EmbreeDepthCameras(const obs::CameraModel& model);
  Status Init();
  // The instance of UAV `uav` in the top-level scene, made on first use.
  unsigned UavInstance(int uav);

  obs::CameraModel model_;
  std::unique_ptr<Handles> rtc_;
  std::vector<Eigen::Vector3f> directions_;  // per pixel, camera frame, forward component 1
  std::string description_;
};

}  // namespace cfsnav::actor::env::render
