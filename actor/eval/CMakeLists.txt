# actor/eval/: evaluation workers, reports, trajectory views and cfsnav-eval. Depends on
# actor/env/ and common/, never on learner/.
add_library(cfsnav_eval STATIC evaluate.cc report.cc perception.cc)
target_link_libraries(cfsnav_eval PUBLIC cfsnav_env_render cfsnav_policy cfsnav_checkpoint cfsnav_config cfsnav_metrics
                      PRIVATE nlohmann_json::nlohmann_json)
# The command cfsnav-eval runs (flags, validation), a policy on a suite (shared with cfsnav-study)
# and the charts (trajectory views, checkpoints.png, tables.png).
add_library(cfsnav_eval_command STATIC eval_command.cc suite_evaluation.cc eval_charts.cc)
target_link_libraries(cfsnav_eval_command PUBLIC cfsnav_eval cfsnav_env_view cfsnav_plot cfsnav_metrics)
add_executable(cfsnav-eval cfsnav_eval_main.cc)
target_link_libraries(cfsnav-eval PRIVATE cfsnav_eval_command)
cfsnav_add_sanitizer_runtime(cfsnav-eval)
# UAVs seen by UAVs: pixel coverage and a policy's reaction (issue 31).
add_executable(cfsnav-perception cfsnav_perception_main.cc)
target_link_libraries(cfsnav-perception PRIVATE cfsnav_eval cfsnav_env_view)
# Studies' spec and arithmetic: results aggregated over seeds and reported (cfsnav-study, which
# orchestrates the trainings and evaluations, is deploy/study/'s).
add_library(cfsnav_study STATIC study.cc study_aggregate.cc study_report.cc run_curves.cc)
target_link_libraries(cfsnav_study PUBLIC cfsnav_config cfsnav_metrics cfsnav_plot cfsnav_stats PRIVATE
                      nlohmann_json::nlohmann_json)
