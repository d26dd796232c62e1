# deploy/: the local-cluster supervisor (setup.sh, the Cyclone DDS XML and, later, the
# container files live here too).
add_executable(cfsnav-launch cfsnav_launch_main.cc)
target_link_libraries(cfsnav-launch PRIVATE cfsnav_config cfsnav_metrics)
add_dependencies(cfsnav-launch cfsnav-learner cfsnav-actor)
