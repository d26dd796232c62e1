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
# Clang checks the locking that common/util/mutex.h's annotations declare (CFSNAV_GUARDED_BY,
# CFSNAV_REQUIRES): a guarded member touched without its mutex does not compile.
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  add_compile_options(-Wthread-safety -Werror=thread-safety)
endif()
if(CFSNAV_NATIVE)
  add_compile_options(-march=native)
endif()

# Sanitized variants (.ci/run builds one of each in a tree of its own): every target of the tree,
# the tests included, is instrumented; the first report aborts the process (no recovery), so a
# finding fails its test.
set(CFSNAV_SANITIZE "" CACHE STRING "Sanitizers: address,undefined | thread | empty (none)")
if(CFSNAV_SANITIZE)
  if(NOT CFSNAV_SANITIZE MATCHES "^(address,undefined|address|undefined|thread)$")
    message(FATAL_ERROR "CFSNAV_SANITIZE = \"${CFSNAV_SANITIZE}\": must be address,undefined, address, undefined or thread")
  endif()
  # -g1: line tables for the reports' stacks, at a fraction of -g's compile time (Eigen).
  add_compile_options(-fsanitize=${CFSNAV_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=${CFSNAV_SANITIZE})
endif()

# libFuzzer targets (tests/fuzz, label fuzz): needs clang. Every library of the tree gets
# libFuzzer's coverage instrumentation; combine with CFSNAV_SANITIZE=address,undefined.
option(CFSNAV_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)
if(CFSNAV_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CFSNAV_FUZZ needs clang (CC=clang CXX=clang++), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Protobuf REQUIRED)
find_package(spdlog REQUIRED)
find_package(ZLIB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)  # every JSON document the processes write

include(cmake/CfsnavTargets.cmake)

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(learner)
add_subdirectory(actor)
add_subdirectory(deploy)
add_subdirectory(flight)

if(CFSNAV_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  find_package(benchmark REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

# Every target's source folder, sources and direct link dependencies, for the layout check
# (tests/layout/check_layout.py: the rooms' rules on the CMake graph as on the includes).
function(cfsnav_write_target_graph file)
  set(dirs ${PROJECT_SOURCE_DIR})
  set(out "")
  while(dirs)
    list(POP_FRONT dirs dir)
    get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
    list(APPEND dirs ${subdirs})
    get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
    foreach(target ${targets})
      get_target_property(type ${target} TYPE)
      if(type STREQUAL "UTILITY")
        continue()
      endif()
      set(links)
      if(NOT type STREQUAL "INTERFACE_LIBRARY")
        get_target_property(links ${target} LINK_LIBRARIES)
      endif()
      get_target_property(interface_links ${target} INTERFACE_LINK_LIBRARIES)
      set(all)
      foreach(list_var links interface_links)
        if(${list_var})
          list(APPEND all ${${list_var}})
        endif()
      endforeach()
      list(REMOVE_DUPLICATES all)
      get_target_property(sources ${target} SOURCES)
      if(NOT sources)
        set(sources "")
      endif()
      string(APPEND out "${target}\t${dir}\t${sources}\t${all}\n")
    endforeach()
  endwhile()
  file(WRITE ${file} "${out}")
endfunction()
cfsnav_write_target_graph(${CMAKE_BINARY_DIR}/layout/targets.tsv)
