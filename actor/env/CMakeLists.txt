# actor/env/: the simulator the actors act in (Bullet world, scenes, obstacles, initialisation,
# reward, episode metrics), the EGL depth renderer, the scene views and cfsnav-scene.
# Depends on common/ only (never common/dds or common/policy).
find_package(Bullet REQUIRED MODULE)

# The only target that includes Bullet.
add_library(cfsnav_env STATIC
  geometry.cc
  terrain.cc
  scenes/scene.cc
  scenes/playground.cc
  scenes/grassland.cc
  scenes/snow_mountain.cc
  scenes/forest.cc
  obstacles/obstacles.cc
  obstacles/cube.cc
  obstacles/sphere.cc
  obstacles/triangle.cc
  obstacles/cylinder.cc
  obstacles/uav.cc
  quadrotor.cc
  init/random_initialisation.cc
  init/circle_initialisation.cc
  init/disc_initialisation.cc
  uav_dynamics.cc
  bullet_world.cc
  ray_cast_cameras.cc
  area_sampled_cameras.cc
  realism.cc
  reward.cc
  hazard_depth.cc
  reachability.cc
  episode_metrics.cc
  swarm_env.cc
  depth_sweep.cc
  scene_stats.cc
  uav_coverage.cc
  scenario.cc)
target_include_directories(cfsnav_env SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})
target_link_libraries(cfsnav_env PUBLIC cfsnav_obs cfsnav_metrics cfsnav_util cfsnav_proto cfsnav_eigen PRIVATE cfsnav_config ${BULLET_LIBRARIES})

# The only target that includes EGL/GL or Embree: the depth cameras (camera.backend).
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(embree 3 REQUIRED CONFIG)  # Debian's libembree-dev
add_library(cfsnav_env_render STATIC
  render/egl_context.cc
  render/meshes.cc
  render/depth_renderer.cc
  render/embree_depth_cameras.cc
  render/cameras_for_config.cc)
target_link_libraries(cfsnav_env_render PUBLIC cfsnav_env PRIVATE OpenGL::OpenGL OpenGL::EGL embree spdlog::spdlog)

# cfsnav-depth-sweep: every camera backend against Bullet's ray cast (actor/env/depth_sweep.h).
add_executable(cfsnav-depth-sweep render/cfsnav_depth_sweep_main.cc)
target_link_libraries(cfsnav-depth-sweep PRIVATE cfsnav_env_render cfsnav_config)

# Scene and trajectory views and depth grids: projections drawn with OpenCV. Only the modules
# used (Debian's per-module -dev packages); OpenCV's CMake config comes with libopencv-dev, which
# would pull in every module, so the three are found directly (cache variables: the tests use
# them too).
find_path(OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
set(OPENCV_LIBRARIES)
foreach(module core imgproc imgcodecs)
  find_library(OPENCV_${module}_LIBRARY opencv_${module} REQUIRED)
  list(APPEND OPENCV_LIBRARIES ${OPENCV_${module}_LIBRARY})
endforeach()
set(OPENCV_LIBRARIES ${OPENCV_LIBRARIES} CACHE INTERNAL "OpenCV core, imgproc, imgcodecs")
add_library(cfsnav_env_view STATIC scene_view.cc)
target_include_directories(cfsnav_env_view SYSTEM PUBLIC ${OPENCV_INCLUDE_DIR})
target_link_libraries(cfsnav_env_view PUBLIC cfsnav_env ${OPENCV_LIBRARIES})

add_executable(cfsnav-scene cfsnav_scene_main.cc)
target_link_libraries(cfsnav-scene PRIVATE cfsnav_env_view cfsnav_env_render cfsnav_config)
