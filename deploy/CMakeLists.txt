# deploy/: the local cluster (the supervisor, the run of child processes, cfsnav-launch), the
# studies that run it (deploy/study/, cfsnav-study), with setup.sh, the Cyclone DDS XML and the
# container files beside them.
add_library(cfsnav_deploy STATIC supervisor.cc validation_runner.cc local_cluster.cc)
target_link_libraries(cfsnav_deploy PUBLIC cfsnav_config cfsnav_metrics cfsnav_checkpoint cfsnav_util)

add_executable(cfsnav-launch cfsnav_launch_main.cc)
target_link_libraries(cfsnav-launch PRIVATE cfsnav_deploy)
cfsnav_add_sanitizer_runtime(cfsnav-launch)
add_dependencies(cfsnav-launch cfsnav-learner cfsnav-actor cfsnav-eval)

# cfsnav-study: plan, train (cfsnav-launch per run), evaluate (cfsnav-eval's suite), report.
add_library(cfsnav_study_command STATIC study/study_plan.cc study/study_training.cc study/study_evaluation.cc
            study/study_outputs.cc study/study_command.cc)
target_link_libraries(cfsnav_study_command PUBLIC cfsnav_study cfsnav_eval_command cfsnav_checkpoint cfsnav_metrics
                      cfsnav_config cfsnav_util)
add_executable(cfsnav-study study/cfsnav_study_main.cc)
target_link_libraries(cfsnav-study PRIVATE cfsnav_study_command)
add_dependencies(cfsnav-study cfsnav-launch cfsnav-eval)
