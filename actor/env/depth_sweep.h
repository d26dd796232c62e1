// The depth-camera sweep (issue 33): a camera backend against Bullet's ray cast, pixel by
// pixel, over random poses in one scene. Geometry that physics has and a camera does not show
// is a policy flying into what it cannot see; the sweep looks for it where it hides: poses
// spread over the flight volume, in clusters of UAVs that see each other's bodies, next to
// obstacles and scenery, and low over the terrain's tile edges (where the renderer's culling
// and Bullet's mesh meet). A pixel agrees when its depth is within abs_tolerance +
// rel_tolerance x the ray cast's; pixels within one pixel of a silhouette (a neighbour whose
// ray hit another surface: another primitive, another part of a compound, or nothing) are not
// compared, since a one-pixel shift there is a whole depth step. Every camera sits where a UAV
// could fly: at least a UAV radius from every surface. Pure function of its arguments.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "actor/env/swarm_env.h"
#include "common/util/status.h"
#include "config.pb.h"

namespace cfsnav::actor::env {

struct SweepOptions {
  int poses = 1000;  // camera images in the scene
  uint64_t seed = 1;
  double abs_tolerance = 0.02;  // metres
  double rel_tolerance = 0.01;  // of the ray cast's depth
  int worst = 10;               // worst pixels kept
};

struct SweepPixel {
  double error = 0;  // |camera - ray cast|, metres
  float camera = 0, ray_cast = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // the camera's pose
  double yaw = 0;
  int image = 0, u = 0, v = 0;
  std::string pose_kind;  // how the pose was drawn ("volume", "swarm", "near item", "tile edge")
  std::string object;     // what the ray cast saw there
};

struct SweepReport {
  long pixels = 0;      // over every image
  long silhouette = 0;  // not compared: within one pixel of a silhouette
  long compared = 0, agreeing = 0;
  long on_geometry = 0;           // compared pixels whose ray hit something within range
  std::vector<SweepPixel> worst;  // largest error first
  // Disagreeing pixels by what the ray cast saw there ("scenery cylinder", "uav", ...).
  std::vector<std::pair<std::string, long>> disagreeing_by_object;
  double agreement() const { return compared > 0 ? static_cast<double>(agreeing) / compared : 0.0; }
};

// The sweep's world: `scene` with 2 obstacles of every shape (the UAV obstacle among them),
// `uavs` UAVs, square images of `size` pixels, the config's other defaults.
config::Config SweepConfig(config::EnvConfig::Scene scene, int uavs, int size);

// Sweeps the cameras `factory` makes (not null) in the world `config` describes (its scene,
// obstacles, camera and swarm size: each render holds env.num_uavs cameras), against
// RayCastCameras in a BulletWorld of the same statics and UAV poses. The obstacles are redrawn
// every 16 images.
Expected<SweepReport> SweepDepthCameras(const config::Config& config, const CameraFactory& factory,
                                        const SweepOptions& options);

}  // namespace cfsnav::actor::env
