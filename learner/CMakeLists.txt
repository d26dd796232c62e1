# learner/: replay, ingest, the SAC+RAE+CFS update, telemetry, the dashboard, cfsnav-learner.
cfsnav_add_scalar_library(NAME cfsnav_sac
  SOURCES
    sac/q_network.cc
    sac/critic.cc
    sac/decoder.cc
    sac/sac_agent.cc
  LIBS cfsnav_policy)

add_library(cfsnav_replay STATIC
  replay/rate_limiter.cc
  replay/replay_buffer.cc
  replay/replay_files.cc
  replay/replay_store.cc)
target_link_libraries(cfsnav_replay PUBLIC cfsnav_obs cfsnav_util cfsnav_eigen cfsnav_proto PRIVATE ZLIB::ZLIB)

add_library(cfsnav_ingest STATIC ingest/ingest.cc)
target_link_libraries(cfsnav_ingest PUBLIC cfsnav_replay cfsnav_dds)

# The dashboard page is one file, compiled in from there.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)  # GLOBAL: the tests use it too
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/http/dashboard.html CFSNAV_DASHBOARD_HTML)
configure_file(http/dashboard_page.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/learner/http/dashboard_page.h @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/http/dashboard.html)
add_library(cfsnav_dashboard STATIC http/dashboard_server.cc http/access_token.cc)
target_include_directories(cfsnav_dashboard PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(cfsnav_dashboard PUBLIC cfsnav_metrics cfsnav_config cfsnav_proto PRIVATE PkgConfig::HTTPLIB
                      nlohmann_json::nlohmann_json)

add_library(cfsnav_telemetry STATIC telemetry.cc metrics_line.cc)
target_link_libraries(cfsnav_telemetry PUBLIC cfsnav_ingest cfsnav_replay cfsnav_sac cfsnav_metrics PRIVATE
                      nlohmann_json::nlohmann_json)

add_library(cfsnav_learner STATIC learner.cc)
target_link_libraries(cfsnav_learner PUBLIC cfsnav_telemetry cfsnav_ingest cfsnav_checkpoint cfsnav_sac cfsnav_dashboard)
add_executable(cfsnav-learner cfsnav_learner_main.cc)
target_link_libraries(cfsnav-learner PRIVATE cfsnav_learner cfsnav_config)
cfsnav_add_sanitizer_runtime(cfsnav-learner)
