# flight/: a trained policy outside the simulator. cfsnav-export writes it as ONNX or as a raw
# float32 file; libcfsnav_policy (a shared library with a C API, installed with its header and a
# CMake package config by `cmake --install`) flies it: no DDS, Bullet or EGL. Depends on common/ only.

# The policy as a flight computer runs it, its metadata, the raw file and the PX4 frames.
add_library(cfsnav_flight STATIC policy_runtime.cc policy_metadata.cc raw_policy_file.cc px4_frames.cc)
target_link_libraries(cfsnav_flight PUBLIC cfsnav_policy cfsnav_checkpoint cfsnav_obs cfsnav_config PRIVATE
                      nlohmann_json::nlohmann_json)

add_library(cfsnav_onnx_export STATIC onnx_export.cc)
target_link_libraries(cfsnav_onnx_export PUBLIC cfsnav_flight PRIVATE cfsnav_onnx_proto)

add_executable(cfsnav-export cfsnav_export_main.cc)
target_link_libraries(cfsnav-export PRIVATE cfsnav_onnx_export cfsnav_checkpoint)

# libcfsnav_policy.so: only the C API's symbols are exported; the static libraries inside stay
# hidden. It links the shared libprotobuf (Debian's libprotobuf.a is not position-independent),
# so its generated types register in the process's descriptor pool (include/cfsnav/cfsnav_policy.h
# says what that rules out).
add_library(cfsnav_policy_library SHARED cfsnav_policy.cc)
set_target_properties(cfsnav_policy_library PROPERTIES OUTPUT_NAME cfsnav_policy EXPORT_NAME policy
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(cfsnav_policy_library PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:include>)
target_link_libraries(cfsnav_policy_library PRIVATE cfsnav_flight)
target_link_options(cfsnav_policy_library PRIVATE -Wl,--exclude-libs,ALL)

# The example, built against the tree here; tests/integration/flight builds it again from an
# installed prefix, as a user would (examples/CMakeLists.txt).
add_executable(cfsnav-replay-episode examples/replay_episode.c)
target_link_libraries(cfsnav-replay-episode PRIVATE cfsnav_policy_library m)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS cfsnav_policy_library EXPORT cfsnav_policyTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES include/cfsnav/cfsnav_policy.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/cfsnav)
install(FILES examples/replay_episode.c examples/CMakeLists.txt DESTINATION ${CMAKE_INSTALL_DATADIR}/cfsnav_policy/example)
install(EXPORT cfsnav_policyTargets NAMESPACE cfsnav:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cfsnav_policy)
configure_package_config_file(cmake/cfsnav_policyConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/cfsnav_policyConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cfsnav_policy)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/cfsnav_policyConfigVersion.cmake
                                 COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/cfsnav_policyConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/cfsnav_policyConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cfsnav_policy)
