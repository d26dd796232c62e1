// The safety term's d_min: the nearest depth in a UAV's image of something it can hit.
//
// The paper's words are "the minimum depth of the image". With a camera that does not pitch
// and a 90 degree field of view, the lower rows always see the ground below, inside d_safe at
// any altitude of the volume: taken literally the term is an altitude penalty paid on every
// step whatever lies ahead. So (a deviation, config reward.safety_depth) a pixel is left out
// when it sees the ground below the UAV's flight level: a point on the ground (or terrain)
// lower than the UAV's underside (its centre minus its radius). Rising terrain that reaches
// the UAV's level, obstacles, scenery and other UAVs all count. WHOLE_IMAGE keeps the literal
// minimum, for runs made before the change.
//
// Each pixel's world point is rebuilt from its depth (obs::CameraModel: z-depth along a level
// optical axis), so no extra render pass is needed. Immutable after construction (per-pixel
// directions precomputed); thread-safe.
#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>

#include "actor/env/terrain.h"
#include "common/obs/camera_model.h"
#include "config.pb.h"

namespace cfsnav::actor::env {

class HazardDepth {
 public:
  HazardDepth(const obs::CameraModel& camera, config::RewardConfig::SafetyDepth mode);

  // d_min of one image (metric z-depth, H x W) taken at `position` with heading `yaw`:
  // max_range when nothing that counts is in view.
  double Nearest(const Eigen::Vector3d& position, double yaw, std::span<const float> depth, const Terrain& terrain,
                 double uav_radius) const;

 private:
  obs::CameraModel camera_;
  config::RewardConfig::SafetyDepth mode_;
  std::vector<Eigen::Vector3d> directions_;  // per pixel, camera frame, forward component 1
};

}  // namespace cfsnav::actor::env
