# tests/ mirrors the source tree: tests/unit/common/config/config_loader_test.cc tests
# common/config/config_loader.cc.
cfsnav_add_test(NAME util_test LABEL unit
  SOURCES unit/common/util/status_test.cc unit/common/util/crc32_test.cc
          unit/common/util/flags_test.cc unit/common/util/logging_test.cc unit/common/util/run_dir_lock_test.cc
          unit/common/util/decimal_test.cc unit/common/util/time_profile_test.cc
  LIBS cfsnav_util)

cfsnav_add_test(NAME subprocess_test LABEL unit
  SOURCES unit/common/util/subprocess_test.cc
  LIBS cfsnav_util)

cfsnav_add_test(NAME mutex_test LABEL unit CONCURRENCY
  SOURCES unit/common/util/mutex_test.cc
  LIBS cfsnav_util)

# Clang's thread-safety analysis refuses an unguarded access (clang is a test tool of setup.sh;
# clang trees also build everything with -Wthread-safety -Werror=thread-safety).
find_program(CFSNAV_CLANGXX clang++ REQUIRED)
add_test(NAME ThreadSafetyAnalysisRefusesAnUnguardedAccess
         COMMAND ${PROJECT_SOURCE_DIR}/tests/unit/common/util/thread_safety_check.sh ${CFSNAV_CLANGXX} ${PROJECT_SOURCE_DIR})
set_tests_properties(ThreadSafetyAnalysisRefusesAnUnguardedAccess PROPERTIES LABELS unit)

cfsnav_add_test(NAME config_test LABEL unit
  SOURCES unit/common/config/config_loader_test.cc unit/common/config/config_override_test.cc
          unit/common/config/config_validate_test.cc unit/common/config/config_text_test.cc
          unit/common/config/cfsnav_config_main_test.cc
  LIBS cfsnav_config)
add_dependencies(config_test cfsnav-config)

cfsnav_add_test(NAME obs_test LABEL unit
  SOURCES unit/common/obs/observation_spec_test.cc unit/common/obs/camera_model_test.cc unit/common/obs/action_command_test.cc
          unit/common/obs/observation_record_test.cc
  LIBS cfsnav_obs)

cfsnav_add_test(NAME nn_test LABEL unit
  SOURCES unit/common/nn/conv2d_test.cc unit/common/nn/conv_transpose2d_test.cc
          unit/common/nn/linear_test.cc unit/common/nn/layer_norm_test.cc
          unit/common/nn/adam_test.cc unit/common/nn/parameter_test.cc unit/common/nn/bf16_test.cc
          unit/common/nn/layer_profile_test.cc
  LIBS cfsnav_nn)

cfsnav_add_test(NAME policy_test LABEL unit
  SOURCES unit/common/policy/cfs_mask_test.cc unit/common/policy/policy_test.cc
  LIBS cfsnav_policy)

# The actor and SAC tests check whole losses by finite differences through deep networks:
# they run the same sources in double precision (cfsnav_add_scalar_library); float32 rounding
# of such a loss exceeds the differences. nn_test checks each layer in float32.
cfsnav_add_test(NAME actor_test LABEL unit
  SOURCES unit/common/policy/gaussian_actor_test.cc
  LIBS cfsnav_policy_f64)

cfsnav_add_test(NAME sac_test LABEL unit
  SOURCES unit/learner/sac/sac_agent_test.cc
  LIBS cfsnav_sac_f64)

# float32, as the learner trains and saves.
cfsnav_add_test(NAME sac_float_test LABEL unit
  SOURCES unit/learner/sac/sac_agent_learning_test.cc unit/learner/sac/sac_agent_state_test.cc
          unit/learner/sac/sac_agent_bf16_test.cc
  LIBS cfsnav_sac)

# The bf16 fallback, forced: oneDNN's ISA capped below AVX-512 BF16 on whatever CPU runs it.
cfsnav_add_test(NAME sac_bf16_fallback_test LABEL unit
  SOURCES unit/learner/sac/sac_agent_bf16_test.cc
  LIBS cfsnav_sac
  ENVIRONMENT_MODIFICATION "DNNL_MAX_CPU_ISA=set:AVX512_CORE"
  TEST_PREFIX "CappedIsa.")

cfsnav_add_bench(NAME cfsnav-bench-learner SOURCES bench/learner_bench.cc
  LIBS cfsnav_sac cfsnav_config benchmark::benchmark ARGS --smoke --steps 2)

cfsnav_add_bench(NAME cfsnav-causal-check SOURCES bench/causal_check.cc
  LIBS cfsnav_sac cfsnav_plot ARGS --seeds 1 --updates 50)

cfsnav_add_test(NAME env_test LABEL unit
  SOURCES unit/actor/env/uav_dynamics_test.cc unit/actor/env/bullet_world_test.cc
          unit/actor/env/reward_test.cc unit/actor/env/episode_metrics_test.cc
          unit/actor/env/init/initialisation_test.cc unit/actor/env/obstacles/obstacles_test.cc
          unit/actor/env/scenes/scene_test.cc unit/actor/env/ray_cast_cameras_test.cc
          unit/actor/env/swarm_env_test.cc unit/actor/env/scenario_test.cc
          unit/actor/env/terrain_test.cc
          unit/actor/env/hazard_depth_test.cc unit/actor/env/reachability_test.cc
          unit/actor/env/quadrotor_test.cc unit/actor/env/realism_test.cc
          unit/actor/env/transition_bounds_test.cc
  LIBS cfsnav_env cfsnav_config)

# Under ASan, Mesa's llvmpipe leaves a few blocks allocated from its JIT-compiled shaders at
# exit: frames of no module, which no LSan suppression can name. Leak checks are off for this
# test only (appended to what the environment sets); every other ASan check stays on.
cfsnav_add_test(NAME render_test LABEL unit
  SOURCES unit/actor/env/render/depth_renderer_test.cc unit/actor/env/render/depth_sweep_test.cc
          unit/actor/env/scene_stats_test.cc
          unit/actor/env/uav_coverage_test.cc
  LIBS cfsnav_env_render
  ENVIRONMENT_MODIFICATION "ASAN_OPTIONS=string_append::detect_leaks=0")

cfsnav_add_bench(NAME cfsnav-bench-env SOURCES bench/env_bench.cc
  LIBS cfsnav_env_render cfsnav_config benchmark::benchmark ARGS --smoke)

cfsnav_add_test(NAME replay_test LABEL unit CONCURRENCY
  SOURCES unit/learner/replay/rate_limiter_test.cc unit/learner/replay/replay_buffer_test.cc
          unit/learner/replay/replay_store_test.cc
  LIBS cfsnav_replay)

cfsnav_add_test(NAME checkpoint_test LABEL unit
  SOURCES unit/common/checkpoint/checkpoint_store_test.cc
  LIBS cfsnav_checkpoint)

cfsnav_add_test(NAME dds_test LABEL unit
  SOURCES unit/common/dds/dds_test.cc unit/common/dds/wire_test.cc unit/common/dds/security_test.cc
  LIBS cfsnav_dds)

cfsnav_add_test(NAME dds_integration_test LABEL integration
  SOURCES integration/common/dds/transitions_between_processes_test.cc
  LIBS cfsnav_dds)

cfsnav_add_test(NAME actor_integration_test LABEL integration
  SOURCES integration/actor/cfsnav_actor_test.cc
  LIBS cfsnav_dds cfsnav_policy cfsnav_config)
add_dependencies(actor_integration_test cfsnav-actor)

cfsnav_add_test(NAME study_integration_test LABEL integration
  SOURCES integration/deploy/cfsnav_study_test.cc
  LIBS cfsnav_util)
add_dependencies(study_integration_test cfsnav-study cfsnav-launch cfsnav-eval cfsnav-learner cfsnav-actor)

cfsnav_add_test(NAME study_test LABEL unit
  SOURCES unit/actor/eval/study_test.cc unit/actor/eval/study_aggregate_test.cc unit/actor/eval/study_report_test.cc
  LIBS cfsnav_study)

cfsnav_add_test(NAME ingest_test LABEL unit CONCURRENCY
  SOURCES unit/learner/ingest/ingest_test.cc
  LIBS cfsnav_ingest)

cfsnav_add_test(NAME numeric_flags_integration_test LABEL integration
  SOURCES integration/numeric_flags_test.cc
  LIBS cfsnav_metrics)
add_dependencies(numeric_flags_integration_test cfsnav-launch cfsnav-actor cfsnav-eval cfsnav-scene cfsnav-perception
                 cfsnav-bench-learner cfsnav-causal-check cfsnav-bench-transport cfsnav-bench-train cfsnav-export
                 cfsnav-bench-policy)

cfsnav_add_test(NAME supervisor_test LABEL unit
  SOURCES unit/deploy/supervisor_test.cc
  LIBS cfsnav_deploy)

cfsnav_add_test(NAME launch_integration_test LABEL integration
  SOURCES integration/deploy/cfsnav_launch_test.cc
  LIBS cfsnav_checkpoint cfsnav_metrics)
add_dependencies(launch_integration_test cfsnav-launch cfsnav-eval)

cfsnav_add_test(NAME learner_integration_test LABEL integration
  SOURCES integration/learner/cfsnav_learner_test.cc
  LIBS cfsnav_dds cfsnav_config cfsnav_metrics)
add_dependencies(learner_integration_test cfsnav-learner cfsnav-actor)

cfsnav_add_bench(NAME cfsnav-bench-transport SOURCES bench/transport_bench.cc
  LIBS cfsnav_ingest cfsnav_policy cfsnav_config ARGS --smoke)
add_dependencies(cfsnav-bench-transport cfsnav-actor)

cfsnav_add_bench(NAME cfsnav-bench-load SOURCES bench/load_bench.cc
  LIBS cfsnav_config cfsnav_metrics cfsnav_obs PkgConfig::HTTPLIB ARGS --publishers 2 --minutes 0.5 --replay-capacity 2000 --out runs/load-smoke)
add_dependencies(cfsnav-bench-load cfsnav-learner cfsnav-bench-transport)

cfsnav_add_bench(NAME cfsnav-bench-train SOURCES bench/train_bench.cc
  LIBS cfsnav_study cfsnav_config cfsnav_metrics
  ARGS --precisions fp32 --actors 1 --seeds 7 --target 0.05 --max-seconds 240 --out runs/bench-train-smoke)
add_dependencies(cfsnav-bench-train cfsnav-launch cfsnav-learner cfsnav-actor cfsnav-eval)

cfsnav_add_bench(NAME cfsnav-stats-check SOURCES bench/stats_check.cc
  LIBS cfsnav_stats cfsnav_util ARGS --studies 20)

cfsnav_add_test(NAME stats_test LABEL unit
  SOURCES unit/common/stats/distributions_test.cc unit/common/stats/intervals_test.cc
          unit/common/stats/permutation_test_test.cc unit/common/stats/multiple_comparisons_test.cc
          unit/common/stats/power_test.cc unit/common/stats/moments_test.cc
  LIBS cfsnav_stats)

cfsnav_add_test(NAME plot_test LABEL unit
  SOURCES unit/common/plot/chart_test.cc unit/common/plot/smoothing_test.cc unit/common/plot/curves_plot_test.cc
          unit/common/plot/study_plots_test.cc unit/common/plot/mask_image_test.cc
  LIBS cfsnav_plot ${OPENCV_LIBRARIES})
target_include_directories(plot_test SYSTEM PRIVATE ${OPENCV_INCLUDE_DIR})

# The policy outside the simulator (flight/): the exported ONNX model read by OpenCV's DNN module
# and python3-onnx (Debian's /usr/bin/python3, where python3-onnx installs), the raw file, the
# runtime and the PX4 frames.
find_library(OPENCV_dnn_LIBRARY opencv_dnn REQUIRED)
find_program(CFSNAV_ONNX_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
set(cfsnav_flight_test_definitions CFSNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}" CFSNAV_ONNX_PYTHON="${CFSNAV_ONNX_PYTHON}"
    CFSNAV_BUILD_DIR="${CMAKE_BINARY_DIR}")
cfsnav_add_test(NAME flight_test LABEL unit
  SOURCES unit/flight/onnx_export_test.cc unit/flight/policy_runtime_test.cc unit/flight/raw_policy_file_test.cc
          unit/flight/px4_frames_test.cc
  LIBS cfsnav_onnx_export cfsnav_onnx_proto cfsnav_config ${OPENCV_dnn_LIBRARY} ${OPENCV_LIBRARIES})
target_include_directories(flight_test SYSTEM PRIVATE ${OPENCV_INCLUDE_DIR})
target_compile_definitions(flight_test PRIVATE ${cfsnav_flight_test_definitions})

# The export and the library as a user runs them: a short quick-start training, cfsnav-export as
# README says, an evaluation's recorded observations through OpenCV's DNN, python3-onnx and the
# library; the library installed by `cmake --install` and its example built against the prefix.
cfsnav_add_test(NAME flight_integration_test LABEL integration
  SOURCES integration/flight/export_and_fly_test.cc
  LIBS cfsnav_flight cfsnav_config ${OPENCV_dnn_LIBRARY} ${OPENCV_LIBRARIES})
target_include_directories(flight_integration_test SYSTEM PRIVATE ${OPENCV_INCLUDE_DIR})
target_compile_definitions(flight_integration_test PRIVATE ${cfsnav_flight_test_definitions})
add_dependencies(flight_integration_test cfsnav-launch cfsnav-learner cfsnav-actor cfsnav-eval cfsnav-export
                 cfsnav_policy_library)

cfsnav_add_bench(NAME cfsnav-bench-policy SOURCES bench/policy_latency_bench.cc
  LIBS cfsnav_flight cfsnav_config ARGS --iterations 20 --uavs 1,8 --out runs/bench-policy-smoke)
target_compile_definitions(cfsnav-bench-policy PRIVATE ${cfsnav_flight_test_definitions})

cfsnav_add_test(NAME scene_view_test LABEL unit
  SOURCES unit/actor/env/scene_view_test.cc
  LIBS cfsnav_env_view)

cfsnav_add_test(NAME eval_test LABEL unit
  SOURCES unit/actor/eval/eval_test.cc
  LIBS cfsnav_eval)

cfsnav_add_test(NAME configs_test LABEL unit
  SOURCES unit/configs/configs_test.cc
  LIBS cfsnav_config cfsnav_env cfsnav_study)

cfsnav_add_test(NAME dashboard_integration_test LABEL integration
  SOURCES integration/learner/dashboard_test.cc
  LIBS cfsnav_metrics protobuf::libprotobuf PkgConfig::HTTPLIB)
target_compile_definitions(dashboard_integration_test PRIVATE CFSNAV_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/tests/output")
add_dependencies(dashboard_integration_test cfsnav-launch cfsnav-learner cfsnav-actor)

cfsnav_add_test(NAME access_token_test LABEL unit
  SOURCES unit/learner/http/access_token_test.cc unit/learner/http/dashboard_page_test.cc
  LIBS cfsnav_dashboard)

cfsnav_add_test(NAME telemetry_test LABEL unit CONCURRENCY
  SOURCES unit/learner/telemetry_test.cc unit/learner/metrics_line_test.cc
  LIBS cfsnav_telemetry protobuf::libprotobuf)

cfsnav_add_test(NAME metrics_test LABEL unit CONCURRENCY
  SOURCES unit/common/metrics/registry_test.cc unit/common/metrics/metrics_record_test.cc
          unit/common/metrics/metrics_log_test.cc unit/common/metrics/validation_log_test.cc
          unit/common/metrics/mask_log_test.cc unit/common/metrics/episode_outcome_test.cc
          unit/common/metrics/training_keys_test.cc unit/common/metrics/run_layout_test.cc
  LIBS cfsnav_metrics protobuf::libprotobuf)

# The docker-compose deployment (a Docker engine needed: .ci/run adds -L docker when one answers).
add_test(NAME DockerComposeTest COMMAND ${PROJECT_SOURCE_DIR}/tests/docker/compose_test.sh)
# COST: started first, so that its image build (about 9 of CI's minutes) overlaps the other tests
# instead of running alone after them.
set_tests_properties(DockerComposeTest PROPERTIES LABELS docker TIMEOUT 1800 SKIP_RETURN_CODE 77 COST 10000)
# The Docker Swarm stack on a swarm this engine makes and leaves (skipped where it is in one
# already, or has no swarm support). After the compose test, whose image it reuses: two image
# builds, or two trainings, at once would share this machine's two cores.
add_test(NAME DockerSwarmTest COMMAND ${PROJECT_SOURCE_DIR}/tests/docker/swarm_test.sh)
set_tests_properties(DockerSwarmTest PROPERTIES LABELS docker TIMEOUT 1800 SKIP_RETURN_CODE 77 COST 9000
                     DEPENDS DockerComposeTest RESOURCE_LOCK docker_engine)
set_tests_properties(DockerComposeTest PROPERTIES RESOURCE_LOCK docker_engine)

# The Kubernetes manifests (deploy/k8s) rendered by kubectl kustomize and read strictly against
# the API's types (python3-kubernetes), with cfsnav's rules; and the checker on faulty copies.
# Skipped (77) without kubectl or python3-kubernetes. Both are Debian python3 scripts.
add_test(NAME K8sManifestsCheck COMMAND ${PROJECT_SOURCE_DIR}/tests/k8s/check_manifests.py --root ${PROJECT_SOURCE_DIR})
add_test(NAME K8sManifestsCheckSelfTest COMMAND ${PROJECT_SOURCE_DIR}/tests/k8s/check_manifests_test.py)
set_tests_properties(K8sManifestsCheck K8sManifestsCheckSelfTest PROPERTIES LABELS unit SKIP_RETURN_CODE 77)

# The rooms' dependency rules (docs/architecture.md): every include and every target's links,
# and the checker's own test on small trees with each kind of violation.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME LayoutCheck COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tests/layout/check_layout.py
         --root ${PROJECT_SOURCE_DIR} --targets ${CMAKE_BINARY_DIR}/layout/targets.tsv)
add_test(NAME LayoutCheckSelfTest COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tests/layout/check_layout_test.py)
set_tests_properties(LayoutCheck LayoutCheckSelfTest PROPERTIES LABELS unit)

# The docs' generated blocks (tables cfsnav-study wrote, copied in): each is its file's text.
add_test(NAME DocsGeneratedBlocks COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tests/docs/check_generated_blocks.py
         --root ${PROJECT_SOURCE_DIR} docs/results.md README.md)
add_test(NAME DocsGeneratedBlocksSelfTest COMMAND Python3::Interpreter
         ${PROJECT_SOURCE_DIR}/tests/docs/check_generated_blocks_test.py)
set_tests_properties(DocsGeneratedBlocks DocsGeneratedBlocksSelfTest PROPERTIES LABELS unit)

cfsnav_add_test_groups()

# The chaos soak (tests/chaos/chaos_soak.cc): 30 minutes of random faults on a local cluster, in
# a configuration of its own so that `ctest` and CI skip it: `ctest -C chaos -L chaos`, or run
# build/tests/chaos_soak --minutes N --seed S directly.
add_executable(chaos_soak chaos/chaos_soak.cc)
set_target_properties(chaos_soak PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
target_link_libraries(chaos_soak PRIVATE cfsnav_checkpoint cfsnav_replay cfsnav_metrics cfsnav_config cfsnav_dds
                      PkgConfig::HTTPLIB)
target_compile_definitions(chaos_soak PRIVATE CFSNAV_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(chaos_soak cfsnav-launch cfsnav-learner cfsnav-actor)
add_test(NAME chaos_soak COMMAND chaos_soak --minutes 30 CONFIGURATIONS chaos WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(chaos_soak PROPERTIES LABELS chaos TIMEOUT 2700)

# libFuzzer targets: a clang tree with -DCFSNAV_FUZZ=ON (-DCFSNAV_SANITIZE=address,undefined),
# see .ci/run. Each feeds its input through the code a process runs on it.
if(CFSNAV_FUZZ)
  cfsnav_add_fuzzer(NAME config_fuzz SOURCES fuzz/config_fuzz.cc LIBS cfsnav_config
                    SEED_DIRS ${PROJECT_SOURCE_DIR}/configs ${PROJECT_SOURCE_DIR}/configs/paper)
  cfsnav_add_fuzzer(NAME checkpoint_fuzz SOURCES fuzz/checkpoint_fuzz.cc LIBS cfsnav_checkpoint cfsnav_sac cfsnav_config)
  cfsnav_add_fuzzer(NAME transitions_fuzz SOURCES fuzz/transitions_fuzz.cc LIBS cfsnav_ingest)
  cfsnav_add_fuzzer(NAME policy_fuzz SOURCES fuzz/policy_fuzz.cc LIBS cfsnav_dds cfsnav_policy cfsnav_config)
  cfsnav_add_fuzzer(NAME actor_status_fuzz SOURCES fuzz/actor_status_fuzz.cc LIBS cfsnav_telemetry protobuf::libprotobuf)
  cfsnav_add_fuzzer(NAME replay_fuzz SOURCES fuzz/replay_fuzz.cc LIBS cfsnav_replay)
  cfsnav_add_fuzzer(NAME study_fuzz SOURCES fuzz/study_fuzz.cc LIBS cfsnav_study cfsnav_metrics)
  cfsnav_add_fuzzer(NAME flight_files_fuzz SOURCES fuzz/flight_files_fuzz.cc LIBS cfsnav_flight cfsnav_config)
  target_compile_definitions(flight_files_fuzz PRIVATE ${cfsnav_flight_test_definitions})
  add_custom_target(fuzzers DEPENDS config_fuzz checkpoint_fuzz transitions_fuzz policy_fuzz actor_status_fuzz replay_fuzz
                                    study_fuzz flight_files_fuzz)
endif()
