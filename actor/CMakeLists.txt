# actor/: the actor process (the actor loop and cfsnav-actor); its rooms env/ (the simulator)
# and eval/ (evaluation) have CMake files of their own.
add_subdirectory(env)
add_subdirectory(eval)

add_library(cfsnav_actor STATIC actor_loop.cc)
target_link_libraries(cfsnav_actor PUBLIC cfsnav_env_render cfsnav_policy cfsnav_dds)
add_executable(cfsnav-actor cfsnav_actor_main.cc)
target_link_libraries(cfsnav-actor PRIVATE cfsnav_actor cfsnav_config)
cfsnav_add_sanitizer_runtime(cfsnav-actor)
