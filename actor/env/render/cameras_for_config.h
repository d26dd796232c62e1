// The depth cameras a config asks for (camera.backend): EGL rendering, or Bullet ray casting
// (env::SwarmEnv's built-in reference, returned as an empty factory). Thread-compatible.
#pragma once

#include "actor/env/swarm_env.h"
#include "config.pb.h"

namespace cfsnav::actor::env::render {

env::CameraFactory CamerasForConfig(const config::Config& config);

}  // namespace cfsnav::actor::env::render
