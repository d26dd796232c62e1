#include "actor/env/render/cameras_for_config.h"

#include "actor/env/render/depth_renderer.h"

namespace cfsnav::actor::env::render {

env::CameraFactory CamerasForConfig(const config::Config& config) {
  if (config.camera().backend() == config::CameraConfig::RAYCAST) return nullptr;
  const int cameras = config.env().num_uavs();
  return [cameras](const env::CameraModel& model) -> Expected<std::unique_ptr<env::DepthCameras>> {
    CFSNAV_ASSIGN_OR_RETURN(auto egl, EglDepthCameras::Create(model, cameras));
    return std::unique_ptr<env::DepthCameras>(std::move(egl));
  };
}

}  // namespace cfsnav::actor::env::render
