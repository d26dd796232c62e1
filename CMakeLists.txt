cmake_minimum_required(VERSION 3.25)
project(cfsnav VERSION 0.1.0 LANGUAGES C CXX)

# Release unless asked otherwise: the learner's update and the simulator are only usable optimised.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# -march=native is worth ~2x for Eigen's GEMM here (AVX-512); switch it off for portable images.
option(CFSNAV_NATIVE "Optimise for the build machine's CPU (-march=native)" ON)
option(CFSNAV_BUILD_TESTS "Build unit/integration tests and benchmarks" ON)

add_compile_options(-Wall -Wextra)
if(CFSNAV_NATIVE)
  add_compile_options(-march=native)
endif()

find_package(Protobuf REQUIRED)
find_package(spdlog REQUIRED)
find_package(ZLIB REQUIRED)

include(cmake/CfsnavTargets.cmake)

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(learner)
add_subdirectory(actor)
add_subdirectory(deploy)

if(CFSNAV_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  find_package(benchmark REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
