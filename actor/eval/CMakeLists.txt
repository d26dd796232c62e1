# actor/eval/: evaluation workers, reports, trajectory views and cfsnav-eval. Depends on
# actor/env/ and common/, never on learner/.
add_library(cfsnav_eval STATIC checkpoint_policy.cc evaluate.cc report.cc)
target_link_libraries(cfsnav_eval PUBLIC cfsnav_env_render cfsnav_policy cfsnav_checkpoint cfsnav_config)
# The command cfsnav-eval runs (flags, suites, reports, trajectory views, checkpoints.png).
add_library(cfsnav_eval_command STATIC eval_command.cc)
target_link_libraries(cfsnav_eval_command PUBLIC cfsnav_eval cfsnav_env_view cfsnav_plot cfsnav_metrics)
add_executable(cfsnav-eval cfsnav_eval_main.cc)
target_link_libraries(cfsnav-eval PRIVATE cfsnav_eval_command)
