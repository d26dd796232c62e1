// The depth cameras a config asks for (camera.backend): EGL rendering, or Bullet ray casting
// (sim::SwarmEnv's built-in reference, returned as an empty factory). Thread-compatible.
#pragma once

#include "actor/sim/swarm_env.h"
#include "config.pb.h"

namespace cfsnav::render {

sim::CameraFactory CamerasForConfig(const config::Config& config);

}  // namespace cfsnav::render
