# deploy/: the local cluster (the supervisor, the run of child processes, cfsnav-launch), with
# setup.sh, the Cyclone DDS XML and the container files beside them.
add_library(cfsnav_deploy STATIC supervisor.cc validation_runner.cc local_cluster.cc)
target_link_libraries(cfsnav_deploy PUBLIC cfsnav_config cfsnav_metrics cfsnav_checkpoint cfsnav_util)

add_executable(cfsnav-launch cfsnav_launch_main.cc)
target_link_libraries(cfsnav-launch PRIVATE cfsnav_deploy)
cfsnav_add_sanitizer_runtime(cfsnav-launch)
add_dependencies(cfsnav-launch cfsnav-learner cfsnav-actor cfsnav-eval)
