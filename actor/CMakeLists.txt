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
  sim/swarm_env.cc)
target_include_directories(cfsnav_sim SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})
target_link_libraries(cfsnav_sim PUBLIC cfsnav_util cfsnav_proto cfsnav_eigen PRIVATE ${BULLET_LIBRARIES})

# The only target that includes EGL/GL.
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
add_library(cfsnav_render STATIC
  render/egl_context.cc
  render/meshes.cc
  render/depth_renderer.cc)
target_link_libraries(cfsnav_render PUBLIC cfsnav_sim PRIVATE OpenGL::OpenGL OpenGL::EGL)
