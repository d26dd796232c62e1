# The two helpers every test and benchmark goes through.
#
# cfsnav_add_test(NAME <name> SOURCES <files...> [LIBS <targets...>] LABEL unit|integration|docker
#                 [CONCURRENCY])
#   A GoogleTest executable whose cases are discovered into CTest, each labelled LABEL
#   (and `concurrency` too when CONCURRENCY is given, for the sanitizer runs).
#
# cfsnav_add_bench(NAME <name> SOURCES <files...> [LIBS <targets...>] [ARGS <smoke args...>])
#   A Google Benchmark (or end-to-end throughput) executable in build/bin, registered with CTest
#   under the label `bench` in a configuration of its own, so `ctest` and CI skip it and
#   `ctest -C bench -L bench` runs it.

function(cfsnav_add_test)
  cmake_parse_arguments(T "CONCURRENCY" "NAME;LABEL" "SOURCES;LIBS" ${ARGN})
  if(NOT T_LABEL MATCHES "^(unit|integration|docker)$")
    message(FATAL_ERROR "cfsnav_add_test(${T_NAME}): LABEL must be unit, integration or docker")
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  set_target_properties(${T_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gmock GTest::gtest_main)
  set(labels ${T_LABEL})
  if(T_CONCURRENCY)
    list(APPEND labels concurrency)
  endif()
  gtest_discover_tests(${T_NAME}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES LABELS "${labels}"
    DISCOVERY_TIMEOUT 60)
endfunction()

function(cfsnav_add_bench)
  cmake_parse_arguments(B "" "NAME" "SOURCES;LIBS;ARGS" ${ARGN})
  add_executable(${B_NAME} ${B_SOURCES})
  target_link_libraries(${B_NAME} PRIVATE ${B_LIBS})
  add_test(NAME ${B_NAME} COMMAND ${B_NAME} ${B_ARGS} CONFIGURATIONS bench
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(${B_NAME} PROPERTIES LABELS bench)
endfunction()
