// Pictures of a swarm world with OpenCV: orthographic views (top x-y, front y-z, side x-z) and
// a perspective view of the arena, its background (scenery in light grey, the terrain as
// contour-following grid lines, perspective only), obstacles, starts (green discs) and goals
// (red rings), and, when given, each UAV's flown path in a colour of its own with a cross where
// it failed (without paths, a line joins each start to its goal); and a grid of every UAV's
// depth image.
// Written as PNG. Pure functions of their inputs; thread-safe.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "actor/env/geometry.h"
#include "actor/env/scenes/scene.h"
#include "common/obs/camera_model.h"
#include "common/util/status.h"

namespace cfsnav::actor::env {

enum class View { kTop, kFront, kSide, kPerspective };
inline constexpr View kAllViews[] = {View::kTop, View::kFront, View::kSide, View::kPerspective};
const char* ViewName(View view);  // "top", "front", "side", "perspective"

struct SceneDrawing {
  ArenaSize arena;
  Geometry background;  // optional: ground, terrain, scenery
  Geometry obstacles;
  std::vector<Eigen::Vector3d> starts, goals;
  std::vector<std::vector<Eigen::Vector3d>> paths;  // per UAV; empty: no trajectories
  std::vector<char> failed;                         // per UAV, with paths: a collision, ground or bounds
  std::string title;                                // drawn under the view's name
};

Status WriteSceneView(const SceneDrawing& scene, View view, const std::string& path);

// depth: normalised [0, 1], image after image, each H x W (near is bright). Each image is
// labelled with labels[i], or with its index where labels is empty.
Status WriteDepthGrid(const std::vector<float>& depth, int images, const obs::CameraModel& camera,
                      const std::string& path, const std::vector<std::string>& labels = {});

}  // namespace cfsnav::actor::env
