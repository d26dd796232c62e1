#include "actor/render/cameras_for_config.h"

#include "actor/render/depth_renderer.h"

namespace cfsnav::render {

sim::CameraFactory CamerasForConfig(const config::Config& config) {
  if (config.camera().backend() == config::CameraConfig::RAYCAST) return nullptr;
  const int cameras = config.env().num_uavs();
  return [cameras](const sim::CameraModel& model) -> Expected<std::unique_ptr<sim::DepthCameras>> {
    CFSNAV_ASSIGN_OR_RETURN(auto egl, EglDepthCameras::Create(model, cameras));
    return std::unique_ptr<sim::DepthCameras>(std::move(egl));
  };
}

}  // namespace cfsnav::render
