// Pictures of a swarm world with OpenCV: orthographic views (top x-y, front y-z, side x-z) of
// the arena, its obstacles, starts (green discs) and goals (red rings) with a line joining
// each pair, and a grid of every UAV's depth image. Written as PNG. Pure functions of their
// inputs; thread-safe.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "actor/sim/camera_model.h"
#include "actor/sim/geometry.h"
#include "actor/sim/scene.h"
#include "common/util/status.h"

namespace cfsnav::plot {

enum class View { kTop, kFront, kSide };

struct SceneDrawing {
  sim::ArenaSize arena;
  sim::Geometry obstacles;
  std::vector<Eigen::Vector3d> starts, goals;
};

Status WriteSceneView(const SceneDrawing& scene, View view, const std::string& path);

// depth: normalised [0, 1], UAV after UAV, each H x W (near is bright).
Status WriteDepthGrid(const std::vector<float>& depth, int uavs, const sim::CameraModel& camera, const std::string& path);

}  // namespace cfsnav::plot
