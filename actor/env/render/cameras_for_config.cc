#include "actor/env/render/cameras_for_config.h"

#include <spdlog/spdlog.h>

#include "actor/env/render/depth_renderer.h"
#include "actor/env/render/embree_depth_cameras.h"

namespace cfsnav::actor::env::render {

env::CameraFactory CamerasForConfig(const config::Config& config) {
  const config::CameraConfig::Backend backend = config.camera().backend();
  if (backend == config::CameraConfig::RAYCAST) return nullptr;
  const int cameras = config.env().num_uavs();
  // On a CPU, llvmpipe draws the open playground faster than Embree traces it (0.8x,
  // docs/journal/worlds.md); every scene with scenery is faster traced.
  const bool scenery = config.env().scene() != config::EnvConfig::PLAYGROUND;
  return [backend, cameras, scenery](const obs::CameraModel& model) -> Expected<std::unique_ptr<env::DepthCameras>> {
    if (backend == config::CameraConfig::EMBREE) {
      CFSNAV_ASSIGN_OR_RETURN(auto embree, EmbreeDepthCameras::Create(model));
      return std::unique_ptr<env::DepthCameras>(std::move(embree));
    }
    CFSNAV_ASSIGN_OR_RETURN(auto egl, EglDepthCameras::Create(model, cameras));
    if (backend == config::CameraConfig::AUTO && egl->software() && scenery) {
      CFSNAV_ASSIGN_OR_RETURN(auto embree, EmbreeDepthCameras::Create(model));
      spdlog::debug("camera.backend AUTO: {} (EGL is {}, a CPU rasteriser)", embree->description(), egl->description());
      return std::unique_ptr<env::DepthCameras>(std::move(embree));
    }
    return std::unique_ptr<env::DepthCameras>(std::move(egl));
  };
}

}  // namespace cfsnav::actor::env::render
