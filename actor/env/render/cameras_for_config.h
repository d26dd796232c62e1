// The depth cameras a config asks for (camera.backend): EGL rendering, Embree ray casting, AUTO
// (EGL where its renderer is a GPU's, Embree where it is one of Mesa's CPU rasterisers: on a
// CPU, Embree's rays are several times faster than llvmpipe, docs/results.md "A CPU depth
// camera"), or Bullet ray casting (env::SwarmEnv's built-in reference, returned as an empty
// factory). Thread-compatible.
#pragma once

#include "actor/env/swarm_env.h"
#include "config.pb.h"

namespace cfsnav::actor::env::render {

env::CameraFactory CamerasForConfig(const config::Config& config);

}  // namespace cfsnav::actor::env::render
