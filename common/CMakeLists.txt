# common/: what the actor and learner sides both need.
add_library(cfsnav_util STATIC
  util/status.cc
  util/crc32.cc
  util/logging.cc
  util/flags.cc
  util/memory.cc
  util/stop_signal.cc
  util/run_dir_lock.cc
  util/decimal.cc
  util/subprocess.cc
  util/atomic_file.cc)
target_include_directories(cfsnav_util PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cfsnav_util PUBLIC spdlog::spdlog PRIVATE ZLIB::ZLIB)

add_library(cfsnav_metrics STATIC metrics/registry.cc metrics/metrics_record.cc metrics/metrics_log.cc
  metrics/validation_log.cc metrics/mask_log.cc metrics/run_layout.cc
  metrics/episode_outcome.cc metrics/training_keys.cc)
target_link_libraries(cfsnav_metrics PUBLIC cfsnav_util PRIVATE nlohmann_json::nlohmann_json)

add_library(cfsnav_config STATIC
  config/config_loader.cc
  config/config_override.cc
  config/config_validate.cc
  config/config_text.cc
  config/config_cli.cc)
target_link_libraries(cfsnav_config PUBLIC cfsnav_util cfsnav_proto)

add_executable(cfsnav-config config/cfsnav_config_main.cc)
target_link_libraries(cfsnav-config PRIVATE cfsnav_config)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# OpenMP only so that Eigen can use more than one thread when a config asks for it (default 1).
find_package(OpenMP REQUIRED)
# oneDNN: the bf16 precision mode's convolutions and products (nn/bf16.h). Found by hand:
# Debian's dnnl-config.cmake insists on OpenCL's headers for its GPU runtime, which cfsnav never uses.
find_library(CFSNAV_DNNL_LIBRARY dnnl REQUIRED)
find_path(CFSNAV_DNNL_INCLUDE_DIR oneapi/dnnl/dnnl.hpp REQUIRED)
add_library(cfsnav_dnnl INTERFACE)
target_link_libraries(cfsnav_dnnl INTERFACE ${CFSNAV_DNNL_LIBRARY})
target_include_directories(cfsnav_dnnl SYSTEM INTERFACE ${CFSNAV_DNNL_INCLUDE_DIR})
# GCC 12 reports -Wmaybe-uninitialized inside its own AVX-512 intrinsics when Eigen inlines them
# (GCC bug 105593: _mm512_undefined_*); not ours to fix, and it drowns real warnings.
add_library(cfsnav_eigen INTERFACE)
target_link_libraries(cfsnav_eigen INTERFACE Eigen3::Eigen OpenMP::OpenMP_CXX)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(cfsnav_eigen INTERFACE -Wno-maybe-uninitialized)
endif()

# The shapes of what a UAV observes and does, and the depth frames' encoding.
add_library(cfsnav_obs STATIC obs/observation_spec.cc obs/transition_bounds.cc obs/camera_model.cc obs/action_command.cc
  obs/observation_record.cc)
target_link_libraries(cfsnav_obs PUBLIC cfsnav_util cfsnav_proto cfsnav_eigen)

cfsnav_add_scalar_library(NAME cfsnav_nn
  SOURCES
    nn/parameter.cc
    nn/conv_kernels.cc
    nn/conv2d.cc
    nn/conv_transpose2d.cc
    nn/linear.cc
    nn/layer_norm.cc
    nn/init.cc
    nn/adam.cc
    nn/gradcheck.cc
    nn/bf16.cc
    nn/layer_profile.cc
  PUBLIC_LIBS cfsnav_util cfsnav_eigen cfsnav_dnnl)

cfsnav_add_scalar_library(NAME cfsnav_policy
  SOURCES
    policy/policy_spec.cc
    policy/conv_trunk.cc
    policy/encoder_head.cc
    policy/cfs_mask.cc
    policy/gaussian_actor.cc
    policy/policy.cc
  LIBS cfsnav_nn
  PUBLIC_LIBS cfsnav_obs cfsnav_proto)

# The only target that includes Cyclone DDS.
find_package(CycloneDDS REQUIRED)
# deploy/cyclonedds.xml is the one copy of the default profile: compiled in from there.
file(READ ${PROJECT_SOURCE_DIR}/deploy/cyclonedds.xml CFSNAV_LOOPBACK_XML)
configure_file(dds/loopback_xml.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/common/dds/loopback_xml.h @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/deploy/cyclonedds.xml)
# DDS Security's plugins: Debian ships them beside libddsc, in a directory of their own.
get_target_property(cfsnav_ddsc_library CycloneDDS::ddsc LOCATION)
get_filename_component(cfsnav_ddsc_dir "${cfsnav_ddsc_library}" DIRECTORY)
find_path(CFSNAV_DDS_SECURITY_PLUGIN_DIR libdds_security_auth.so
  PATHS ${cfsnav_ddsc_dir}/libddsc0debian ${cfsnav_ddsc_dir} NO_DEFAULT_PATH)
if(NOT CFSNAV_DDS_SECURITY_PLUGIN_DIR)
  message(WARNING "Cyclone DDS security plugins not found near ${cfsnav_ddsc_dir}: transport.security needs plugin_dir")
  set(CFSNAV_DDS_SECURITY_PLUGIN_DIR "")
endif()
add_library(cfsnav_dds STATIC dds/dds.cc dds/security.cc dds/topics.cc dds/wire.cc)
target_include_directories(cfsnav_dds PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_definitions(cfsnav_dds PRIVATE CFSNAV_DDS_SECURITY_PLUGIN_DIR="${CFSNAV_DDS_SECURITY_PLUGIN_DIR}")
target_link_libraries(cfsnav_dds PUBLIC cfsnav_obs cfsnav_metrics cfsnav_util cfsnav_proto cfsnav_idl CycloneDDS::ddsc)

# Checkpoint files: the store of a run directory, reading and verifying one file.
add_library(cfsnav_checkpoint STATIC checkpoint/checkpoint_store.cc checkpoint/checkpoint_policy.cc)
target_link_libraries(cfsnav_checkpoint PUBLIC cfsnav_util cfsnav_proto PRIVATE cfsnav_config)

# The statistics of studies: distributions, moments, intervals over seeds, permutation tests, adjusted
# p-values, seeds needed (pure arithmetic, no dependencies).
add_library(cfsnav_stats STATIC stats/distributions.cc stats/moments.cc stats/intervals.cc stats/permutation_test.cc
  stats/multiple_comparisons.cc stats/power.cc)
target_include_directories(cfsnav_stats PUBLIC ${PROJECT_SOURCE_DIR})

# Charts (gnuplot, run as a child process: gnuplot-nox from setup.sh) of the learner's metrics,
# the evaluations' results and the study, and cfsnav-plot.
add_library(cfsnav_plot STATIC plot/chart.cc plot/smoothing.cc plot/curves_plot.cc plot/mask_image.cc plot/study_plots.cc)
target_link_libraries(cfsnav_plot PUBLIC cfsnav_metrics cfsnav_stats cfsnav_util)

add_executable(cfsnav-plot plot/cfsnav_plot_main.cc)
target_link_libraries(cfsnav-plot PRIVATE cfsnav_plot)
