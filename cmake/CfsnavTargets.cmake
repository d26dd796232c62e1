# The helpers every test, benchmark and sanitized process goes through.
#
# cfsnav_add_test(NAME <name> SOURCES <files...> [LIBS <targets...>] LABEL unit|integration|docker
#                 [CONCURRENCY] [ENVIRONMENT_MODIFICATION <CTest's VAR=op:value...>] [TEST_PREFIX <p>])
#   A GoogleTest executable whose cases are discovered into CTest, each labelled LABEL
#   (LABEL-concurrency when CONCURRENCY is given: the TSan run selects -L concurrency). The target
#   tests-<label> builds every test executable of a label (cfsnav_add_test_groups). It carries
#   the sanitizer runtime's settings (cfsnav_add_sanitizer_runtime).
#   Tests and benchmarks know build/bin as CFSNAV_BIN_DIR (tests/support/processes.h's Spawn).
#   TEST_PREFIX names the cases <p><suite>.<case>: needed when another executable holds the same
#   cases (CTest would apply one's properties to both).
#
# cfsnav_add_bench(NAME <name> SOURCES <files...> [LIBS <targets...>] [ARGS <smoke args...>])
#   A Google Benchmark (or end-to-end throughput) executable in build/bin, registered with CTest
#   under the label `bench` in a configuration of its own, so `ctest` and CI skip it and
#   `ctest -C bench -L bench` runs it.

# cfsnav_add_sanitizer_runtime(<target>)
#   Under CFSNAV_SANITIZE=thread, <target> carries TSan's suppressions
#   (tests/support/tsan_suppressions.cc), so that no run needs TSAN_OPTIONS to be right: every
#   test and the processes that integration tests run under the sanitizers (cfsnav-learner,
#   cfsnav-actor, cfsnav-launch, cfsnav-eval).
function(cfsnav_add_sanitizer_runtime target)
  if(CFSNAV_SANITIZE STREQUAL "thread")
    target_sources(${target} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support/tsan_suppressions.cc)
  endif()
endfunction()

function(cfsnav_add_test)
  cmake_parse_arguments(T "CONCURRENCY" "NAME;LABEL;TEST_PREFIX" "SOURCES;LIBS;ENVIRONMENT_MODIFICATION" ${ARGN})
  if(NOT T_LABEL MATCHES "^(unit|integration|docker)$")
    message(FATAL_ERROR "cfsnav_add_test(${T_NAME}): LABEL must be unit, integration or docker")
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  set_target_properties(${T_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(${T_NAME} PRIVATE CFSNAV_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  cfsnav_add_sanitizer_runtime(${T_NAME})
  # One label per test: gtest_discover_tests writes properties out flat, so a list of labels
  # would read as "LABELS unit" plus a property named after the second. A CONCURRENCY test is
  # labelled unit-concurrency, which both `ctest -L unit` and `ctest -L concurrency` select
  # (-L is a regular expression).
  set(label ${T_LABEL})
  if(T_CONCURRENCY)
    set(label ${T_LABEL}-concurrency)
    set_property(GLOBAL APPEND PROPERTY CFSNAV_TESTS_concurrency ${T_NAME})
  endif()
  set_property(GLOBAL APPEND PROPERTY CFSNAV_TESTS_${T_LABEL} ${T_NAME})
  set(properties LABELS ${label})
  if(T_ENVIRONMENT_MODIFICATION)
    list(APPEND properties ENVIRONMENT_MODIFICATION "${T_ENVIRONMENT_MODIFICATION}")
  endif()
  # Parameterised suites name their cases (INSTANTIATE_TEST_SUITE_P's name generator); CMake's
  # "pretty values" would append gtest's byte dump of the parameter to those names.
  gtest_discover_tests(${T_NAME}
    NO_PRETTY_VALUES
    TEST_PREFIX "${T_TEST_PREFIX}"
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES ${properties}
    DISCOVERY_TIMEOUT 60)
endfunction()

function(cfsnav_add_bench)
  cmake_parse_arguments(B "" "NAME" "SOURCES;LIBS;ARGS" ${ARGN})
  add_executable(${B_NAME} ${B_SOURCES})
  target_link_libraries(${B_NAME} PRIVATE ${B_LIBS})
  target_compile_definitions(${B_NAME} PRIVATE CFSNAV_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  add_test(NAME ${B_NAME} COMMAND ${B_NAME} ${B_ARGS} CONFIGURATIONS bench
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(${B_NAME} PROPERTIES LABELS bench)
endfunction()

# cfsnav_add_scalar_library(NAME <lib> SOURCES <files...> [LIBS <scalar libs...>] [PUBLIC_LIBS <other...>])
#   The network code is written once over nn::Scalar (common/nn/tensor.h). This defines <lib>
#   (float32, what the binaries use) and <lib>_f64 (the same sources with CFSNAV_NN_DOUBLE, built
#   only when a test links it: the whole-loss gradient checks need double precision). LIBS are
#   scalar libraries too: <lib>_f64 links their _f64 variants.
function(cfsnav_add_scalar_library)
  cmake_parse_arguments(L "" "NAME" "SOURCES;LIBS;PUBLIC_LIBS" ${ARGN})
  add_library(${L_NAME} STATIC ${L_SOURCES})
  target_link_libraries(${L_NAME} PUBLIC ${L_LIBS} ${L_PUBLIC_LIBS})
  set(f64_libs)
  foreach(lib ${L_LIBS})
    list(APPEND f64_libs ${lib}_f64)
  endforeach()
  add_library(${L_NAME}_f64 STATIC EXCLUDE_FROM_ALL ${L_SOURCES})
  target_link_libraries(${L_NAME}_f64 PUBLIC ${f64_libs} ${L_PUBLIC_LIBS})
  target_compile_definitions(${L_NAME}_f64 PUBLIC CFSNAV_NN_DOUBLE)
endfunction()

# cfsnav_add_fuzzer(NAME <name> SOURCES <files...> [LIBS <targets...>] [SEED_DIRS <dirs...>])
#   A libFuzzer target in build/fuzz (CFSNAV_FUZZ trees only) and two tests running it through
#   tests/fuzz/run_fuzzer.sh: <name>_smoke (label fuzz-smoke, CI: the regression inputs of
#   tests/fuzz/regressions/<name>, then 30 s of fuzzing) and <name>_1M (label fuzz: 1,000,000
#   executions). Inputs are read from tests/fuzz/corpus/<name> and SEED_DIRS; new ones are
#   written under the build tree only.
function(cfsnav_add_fuzzer)
  cmake_parse_arguments(F "" "NAME" "SOURCES;LIBS;SEED_DIRS" ${ARGN})
  add_executable(${F_NAME} ${F_SOURCES})
  set_target_properties(${F_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  target_link_libraries(${F_NAME} PRIVATE ${F_LIBS})
  target_link_options(${F_NAME} PRIVATE -fsanitize=fuzzer)
  set(script ${PROJECT_SOURCE_DIR}/tests/fuzz/run_fuzzer.sh)
  set(common $<TARGET_FILE:${F_NAME}> ${CMAKE_BINARY_DIR}/fuzz/corpus/${F_NAME}
             ${PROJECT_SOURCE_DIR}/tests/fuzz/regressions/${F_NAME} ${PROJECT_SOURCE_DIR}/tests/fuzz/corpus/${F_NAME}
             ${F_SEED_DIRS})
  add_test(NAME ${F_NAME}_smoke COMMAND ${script} -max_total_time=30 ${common} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(${F_NAME}_smoke PROPERTIES LABELS fuzz-smoke TIMEOUT 300)
  add_test(NAME ${F_NAME}_1M COMMAND ${script} -runs=1000000 ${common} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(${F_NAME}_1M PROPERTIES LABELS fuzz TIMEOUT 7200)
endfunction()

# One target per test label, tests-unit, tests-concurrency, ...: what a sanitized tree builds
# (.ci/run), so that it compiles only what the tests it runs need. Call after every
# cfsnav_add_test.
function(cfsnav_add_test_groups)
  foreach(label unit integration concurrency)
    get_property(tests GLOBAL PROPERTY CFSNAV_TESTS_${label})
    add_custom_target(tests-${label})
    if(tests)
      add_dependencies(tests-${label} ${tests})
    endif()
  endforeach()
endfunction()
