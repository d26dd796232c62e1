// The front depth camera: a pinhole at the UAV's centre looking along its heading (x forward,
// y left, z up; no pitch), square pixels, horizontal field of view from the config. Depth is
// z-depth (distance along the optical axis), what depth cameras report, clipped to
// [min_range, max_range]. Shared by the ray-cast camera (actor/env) and the EGL renderer
// (actor/env/render), so that both produce the same image, and by the exported policy and the
// standalone policy library (flight/), which take depth in metres as this camera gives it. Its
// resolution is the observation's frame (observation_spec.h); how frames are encoded is the
// observation's too. A value type.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "config.pb.h"

namespace cfsnav::obs {

struct CameraModel {
  // Zero until FromConfig (or a test) sets them: the config's camera section is the one source.
  int width = 0, height = 0;            // pixels
  double horizontal_fov = 0;            // radians
  double min_range = 0, max_range = 0;  // metres
  double noise_stddev = 0;              // metres
  int samples_per_pixel = 1;            // rays per pixel side (camera.samples_per_pixel)

  static CameraModel FromConfig(const config::CameraConfig& camera);
  double focal_px() const;  // fx = fy
  double vertical_fov() const;
  // Direction of pixel (u, v) (u right, v down, through pixel centres) in the camera frame,
  // with forward component 1: a hit at parameter t along it has z-depth t.
  Eigen::Vector3d PixelDirection(int u, int v) const;
  // (metric z-depth - min_range) / (max_range - min_range), clipped to [0, 1].
  float Normalise(double depth) const;
  // Normalised depth back to metres.
  double Metric(float normalised) const;
  // The camera the rays are cast or rendered for: samples_per_pixel times the resolution, the
  // same field of view and range, one ray per (finer) pixel. Itself at one sample per pixel.
  CameraModel RayModel() const;
};

}  // namespace cfsnav::obs
