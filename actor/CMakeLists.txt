# actor/: the simulator, the depth renderer, the actor loop and evaluation.
find_package(Bullet REQUIRED MODULE)

# The only target that includes Bullet.
add_library(cfsnav_sim STATIC
  sim/geometry.cc
  sim/scene.cc
  sim/scenes/playground.cc
  sim/scenes/grassland.cc
  sim/scenes/snow_mountain.cc
  sim/scenes/forest.cc
  sim/obstacles.cc
  sim/obstacles/cube.cc
  sim/obstacles/sphere.cc
  sim/obstacles/triangle.cc
  sim/obstacles/cylinder.cc
  sim/init/random_initialisation.cc
  sim/init/circle_initialisation.cc
  sim/uav_dynamics.cc
  sim/camera_model.cc
  sim/bullet_world.cc
  sim/ray_cast_cameras.cc
  sim/reward.cc
  sim/episode_metrics.cc
  sim/swarm_env.cc
  sim/scenario.cc)
target_include_directories(cfsnav_sim SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})
target_link_libraries(cfsnav_sim PUBLIC cfsnav_util cfsnav_proto cfsnav_eigen PRIVATE ${BULLET_LIBRARIES})

# The only target that includes EGL/GL.
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
add_library(cfsnav_render STATIC
  render/egl_context.cc
  render/meshes.cc
  render/depth_renderer.cc
  render/cameras_for_config.cc)
target_link_libraries(cfsnav_render PUBLIC cfsnav_sim PRIVATE OpenGL::OpenGL OpenGL::EGL)

# Only the OpenCV modules used (Debian's per-module -dev packages); OpenCV's CMake config comes
# with libopencv-dev, which would pull in every module, so the three are found directly.
find_path(OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(module core imgproc imgcodecs)
  find_library(OPENCV_${module}_LIBRARY opencv_${module} REQUIRED)
  list(APPEND OPENCV_LIBRARIES ${OPENCV_${module}_LIBRARY})
endforeach()
add_library(cfsnav_plot STATIC plot/scene_plot.cc plot/curves_plot.cc)
target_include_directories(cfsnav_plot SYSTEM PUBLIC ${OPENCV_INCLUDE_DIR})
target_link_libraries(cfsnav_plot PUBLIC cfsnav_sim ${OPENCV_LIBRARIES})

add_executable(cfsnav-plot plot/cfsnav_plot_main.cc)
target_link_libraries(cfsnav-plot PRIVATE cfsnav_plot)

add_executable(cfsnav-scene cfsnav_scene_main.cc)
target_link_libraries(cfsnav-scene PRIVATE cfsnav_plot cfsnav_render cfsnav_config)

add_library(cfsnav_actor STATIC actor_loop.cc)
target_link_libraries(cfsnav_actor PUBLIC cfsnav_render cfsnav_policy cfsnav_dds)
add_executable(cfsnav-actor cfsnav_actor_main.cc)
target_link_libraries(cfsnav-actor PRIVATE cfsnav_actor cfsnav_config)

add_library(cfsnav_eval STATIC eval/checkpoint_policy.cc eval/evaluate.cc eval/report.cc)
target_link_libraries(cfsnav_eval PUBLIC cfsnav_render cfsnav_policy cfsnav_checkpoint cfsnav_config)
add_executable(cfsnav-eval eval/cfsnav_eval_main.cc)
target_link_libraries(cfsnav-eval PRIVATE cfsnav_eval cfsnav_plot)
