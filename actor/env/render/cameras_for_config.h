// The depth cameras a config asks for (camera.backend): EGL rendering, Embree ray casting, AUTO
// (EGL where its renderer is a GPU's; where it is one of Mesa's CPU rasterisers, Embree in the
// scenes with scenery, 1.5-2x llvmpipe's speed there, and EGL in the open playground, where
// llvmpipe is faster: docs/journal/worlds.md, "Worlds that are right and fast"), or Bullet ray casting
// (env::SwarmEnv's built-in reference, returned as an empty factory). Thread-compatible.
#pragma once

#include "actor/env/swarm_env.h"
#include "config.pb.h"

namespace cfsnav::actor::env::render {

env::CameraFactory CamerasForConfig(const config::Config& config);

}  // namespace cfsnav::actor::env::render
