// EglDepthCameras: every UAV's front depth camera rendered with OpenGL in a headless EGL
// context (env::DepthCameras). One instanced draw per primitive kind and camera, after culling
// to the camera's frustum (cost follows triangles drawn, not pixels), and one draw per terrain
// tile in view (the terrain's triangles are uploaded once per terrain, not per episode); all cameras are viewports
// of one float framebuffer read back with a single glReadPixels into a re-used buffer. The
// fragment shader writes linear z-depth, the same quantity as obs::CameraModel and the Bullet
// ray-cast camera. Every GL call that can fail is checked; failures are Status values.
// Owns its GL objects and context. Not thread-safe: use it on the thread that created it.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "actor/env/depth_cameras.h"
#include "actor/env/render/egl_context.h"

namespace cfsnav::actor::env::render {

class EglDepthCameras : public env::DepthCameras {
 public:
  // max_cameras: the most cameras one Render() call may have (the swarm size).
  static Expected<std::unique_ptr<EglDepthCameras>> Create(const obs::CameraModel& model, int max_cameras);
  ~EglDepthCameras() override;

  Status SetStatics(const env::Geometry& statics) override;
  Status Render(const env::SwarmView& view, std::span<float> out) override;

  const std::string& description() const { return context_->description(); }
  bool software() const { return context_->software(); }
  // Triangles drawn by the latest Render(), over all cameras (after culling).
  long triangles_drawn() const { return triangles_drawn_; }

 private:
  // One mesh per primitive kind and level of detail (meshes.h).
  static constexpr int kKinds = 6;  // the kinds with a unit mesh: all but kTerrain
  static constexpr int kMeshes = 2 * kKinds;
  struct Instance {
    Eigen::Matrix4f model;
    Eigen::Vector3f centre;
    float radius = 0;  // bounding sphere
  };
  struct TerrainTile {
    int first = 0, count = 0;  // vertices in terrain_vbo_
    Eigen::Vector3f centre;
    float radius = 0;
  };
  EglDepthCameras(const obs::CameraModel& model, int max_cameras, std::unique_ptr<EglContext> context);
  Status Init();
  void UploadTerrain(const std::shared_ptr<const env::Terrain>& terrain);
  bool InFrustum(const Eigen::Vector3f& centre, float radius, const Eigen::Matrix4f& view) const;

  obs::CameraModel model_;
  int max_cameras_;
  std::unique_ptr<EglContext> context_;
  unsigned program_ = 0, fbo_ = 0, color_ = 0, depth_rb_ = 0;
  int view_loc_ = -1, projection_loc_ = -1;
  std::array<unsigned, kMeshes> vao_{}, mesh_vbo_{}, instance_vbo_{};
  std::array<int, kMeshes> mesh_vertices_{};
  std::array<std::vector<Instance>, kMeshes> statics_;
  std::array<std::vector<Eigen::Matrix4f>, kMeshes> visible_;  // per camera, re-used
  unsigned terrain_vao_ = 0, terrain_vbo_ = 0, identity_vbo_ = 0;
  std::shared_ptr<const env::Terrain> terrain_;  // the one uploaded (null: none)
  std::vector<TerrainTile> terrain_tiles_;
  std::vector<float> readback_;
  long triangles_drawn_ = 0;
};

}  // namespace cfsnav::actor::env::render
