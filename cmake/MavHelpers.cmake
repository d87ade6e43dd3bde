# Project helpers: one way to add a library, a component node, an executable and a test.

# mav_add_library(NAME SOURCES... [DEPS ...])
# A pure algorithm library: Eigen/OpenCV/OctoMap only, never Fast DDS.
function(mav_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# mav_add_component(NAME SOURCES... [DEPS ...])
# The thin DDS node of a component: builds build/bin/mav_<NAME> on top of mav_runtime.
function(mav_add_component name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(mav_${name} ${ARG_SOURCES})
  target_link_libraries(mav_${name} PRIVATE mav_runtime mav_idl ${ARG_DEPS})
endfunction()

# mav_add_test(NAME SOURCES... [DEPS ...] [LABELS unit|integration|e2e] [TIMEOUT s])
# A GoogleTest executable registered with CTest; tests run with MAV_SOURCE_DIR set so they
# find config/ and idl/, and get their own DDS domain from the fixture.
function(mav_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main Threads::Threads)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  # A sanitized build (cmake/MavSanitizers.cmake) runs slower: its factor scales the timeout, and
  # its *SAN_OPTIONS reach the test and every process the test starts.
  if(MAV_SANITIZER_TIMEOUT_FACTOR)
    math(EXPR ARG_TIMEOUT "${ARG_TIMEOUT} * ${MAV_SANITIZER_TIMEOUT_FACTOR}")
  endif()
  set(test_env "MAV_SOURCE_DIR=${CMAKE_SOURCE_DIR}" "MAV_BIN_DIR=${CMAKE_BINARY_DIR}/bin" ${MAV_SANITIZER_TEST_ENV})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT}
    ENVIRONMENT "${test_env}")
endfunction()

# mav_add_benchmark(NAME SOURCES... [DEPS ...]): a Google Benchmark executable in build/bin.
function(mav_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  if(NOT MAV_BUILD_BENCHMARKS)
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark)
endfunction()
