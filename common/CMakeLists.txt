# common/: what the actor and learner sides both need.
add_library(cfsnav_util STATIC
  util/status.cc
  util/crc32.cc
  util/logging.cc
  util/flags.cc)
target_include_directories(cfsnav_util PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cfsnav_util PUBLIC spdlog::spdlog PRIVATE ZLIB::ZLIB)

add_library(cfsnav_config STATIC
  config/config_loader.cc
  config/config_override.cc
  config/config_validate.cc
  config/config_text.cc
  config/config_cli.cc)
target_link_libraries(cfsnav_config PUBLIC cfsnav_util cfsnav_proto)

add_executable(cfsnav-config config/cfsnav_config_main.cc)
target_link_libraries(cfsnav-config PRIVATE cfsnav_config)
