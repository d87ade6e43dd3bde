# Fuzz harnesses (issue 9, "Bad input"): one LLVMFuzzerTestOneInput per parser or validator of
# input from outside (messages, configs, deploy and mission files, datasets, IDL, recordings).
#
#   -DMAV_FUZZ=ON (clang++-14, CMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined ..."):
#       real libFuzzer binaries in <build>/fuzz; tests/fuzz/run_fuzzers.sh runs them long.
#   MAV_FUZZ off (the normal build): each harness links driver_main.cpp, which replays the seed
#       corpus and seeded mutations of it.
# Either way every harness is a CTest test (label unit): a short run over its seeds.
# See tests/fuzz/README.md for the commands.
option(MAV_FUZZ "Build the fuzz harnesses as libFuzzer binaries (clang with -fsanitize=fuzzer-no-link)" OFF)
if(MAV_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "MAV_FUZZ=ON needs clang (libFuzzer), e.g. -DCMAKE_CXX_COMPILER=clang++-14; "
                      "this build uses ${CMAKE_CXX_COMPILER_ID}")
endif()

# clang 14 stops constant evaluation after 2^20 steps (gcc allows 2^33): link_fec's constexpr
# GF(256) product table (gf256.cpp, 65025 entries) needs more, so the library does not compile
# with clang as it is. Raised here for this target until link_fec does it itself.
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang" AND TARGET mav_link_fec)
  target_compile_options(mav_link_fec PRIVATE -fconstexpr-steps=33554432)
endif()

set(MAV_FUZZ_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(MAV_FUZZ_BIN_DIR ${CMAKE_BINARY_DIR}/fuzz)
set(MAV_FUZZ_WORK_DIR ${CMAKE_CURRENT_BINARY_DIR})

# mav_add_fuzzer(NAME SOURCES... DEPS... [INCLUDES dirs...] [MUTATIONS n] [TIMEOUT s])
# Skipped (with a note) when a dependency is not built, e.g. its component is in
# MAV_SKIP_COMPONENTS. The ctest run: the seeds of corpus/NAME, then MUTATIONS inputs.
function(mav_add_fuzzer name)
  cmake_parse_arguments(ARG "" "MUTATIONS;TIMEOUT" "SOURCES;DEPS;INCLUDES" ${ARGN})
  foreach(dep ${ARG_DEPS})
    if(NOT TARGET ${dep})
      message(STATUS "fuzz: ${name} left out (${dep} is not built)")
      return()
    endif()
  endforeach()
  if(NOT ARG_MUTATIONS)
    set(ARG_MUTATIONS 2000)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 60)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} Threads::Threads)
  target_include_directories(${name} PRIVATE ${MAV_FUZZ_DIR} ${ARG_INCLUDES})
  target_compile_definitions(${name} PRIVATE MAV_FUZZ_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${MAV_FUZZ_BIN_DIR})

  set(corpus ${MAV_FUZZ_DIR}/corpus/${name})
  if(MAV_FUZZ)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    # The seeds as -seed_inputs, not as a corpus folder: libFuzzer writes the inputs it finds
    # into its first corpus folder, and the test must leave the source tree alone.
    file(GLOB seeds CONFIGURE_DEPENDS ${corpus}/*)
    list(JOIN seeds "," seed_list)
    file(WRITE ${MAV_FUZZ_WORK_DIR}/${name}.seeds "${seed_list}")
    file(MAKE_DIRECTORY ${MAV_FUZZ_WORK_DIR}/artifacts)
    set(command ${name} -runs=${ARG_MUTATIONS} -seed=1 -timeout=10 -rss_limit_mb=2048
                -seed_inputs=@${MAV_FUZZ_WORK_DIR}/${name}.seeds
                -artifact_prefix=${MAV_FUZZ_WORK_DIR}/artifacts/${name}-)
  else()
    target_sources(${name} PRIVATE ${MAV_FUZZ_DIR}/driver_main.cpp)
    set(command ${name} -mutations=${ARG_MUTATIONS} -seed=1 -crash_file=${MAV_FUZZ_WORK_DIR}/${name}-crash ${corpus})
  endif()
  add_test(NAME ${name} COMMAND ${command})
  # halt_on_error: a UBSan report fails the run like a crash (libFuzzer then saves the input).
  set(env "MAV_SOURCE_DIR=${CMAKE_SOURCE_DIR}" ${MAV_SANITIZER_TEST_ENV})
  if(MAV_FUZZ)
    list(APPEND env "UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1")
  endif()
  if(MAV_SANITIZER_TIMEOUT_FACTOR)
    math(EXPR ARG_TIMEOUT "${ARG_TIMEOUT} * ${MAV_SANITIZER_TIMEOUT_FACTOR}")
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "unit;fuzz" TIMEOUT ${ARG_TIMEOUT} ENVIRONMENT "${env}")
endfunction()

set(src ${CMAKE_SOURCE_DIR}/components)

mav_add_fuzzer(fuzz_cdr SOURCES fuzz_cdr.cpp DEPS mav_idl mav_introspection INCLUDES ${src}/runtime/include)
mav_add_fuzzer(fuzz_validators
  SOURCES fuzz_validators.cpp ${src}/runtime/src/validators.cpp ${src}/controller/node/controller_msgs.cpp
          ${src}/sim/node/sim_msgs.cpp
  DEPS mav_idl mav_msgconv mav_controller_core mav_sim_core INCLUDES ${src}/runtime/include ${src}/controller/node ${src}/sim/node)
mav_add_fuzzer(fuzz_config SOURCES fuzz_config.cpp DEPS mav_config)
mav_add_fuzzer(fuzz_options
  SOURCES fuzz_options.cpp
          ${src}/sim/node/sim_node_options.cpp
          ${src}/sensors/node/sensors_options.cpp
          ${src}/state_estimator/node/estimator_node_options.cpp
          ${src}/controller/node/controller_node_options.cpp
          ${src}/direct_vo/node/vo_node_options.cpp
          ${src}/mapper/node/mapper_node_options.cpp
          ${src}/planner/node/planner_node_options.cpp
  DEPS mav_sim_core mav_sensors_core mav_state_estimator_core mav_controller_core mav_direct_vo_core mav_mapper_core
       mav_planner_core mav_monitor_core mav_recorder_core mav_world_core mav_link_fec mav_mcap mav_semidense_core
  INCLUDES ${src}/sim/node ${src}/sensors/node ${src}/state_estimator/node ${src}/controller/node
           ${src}/direct_vo/node ${src}/mapper/node ${src}/planner/node)
mav_add_fuzzer(fuzz_deploy SOURCES fuzz_deploy.cpp DEPS mav_launch)
# The mission and campaign loaders live in the `mav` tool's sources: compiled in, tools untouched.
mav_add_fuzzer(fuzz_mission
  SOURCES fuzz_mission.cpp ${src}/tools/src/mission_spec.cpp ${src}/tools/src/campaign.cpp
  DEPS mav_planner_core mav_config nlohmann_json::nlohmann_json INCLUDES ${src}/tools/src)
mav_add_fuzzer(fuzz_euroc SOURCES fuzz_euroc.cpp DEPS mav_sensors_core)
mav_add_fuzzer(fuzz_tum SOURCES fuzz_tum.cpp DEPS mav_sensors_core)
mav_add_fuzzer(fuzz_mcap SOURCES fuzz_mcap.cpp DEPS mav_mcap)
mav_add_fuzzer(fuzz_planner_library SOURCES fuzz_planner_library.cpp DEPS mav_planner_core)
mav_add_fuzzer(fuzz_idl SOURCES fuzz_idl.cpp DEPS mav_introspection)
mav_add_fuzzer(fuzz_specs SOURCES fuzz_specs.cpp DEPS mav_link mav_sensors_core mav_mcap mav_controller_core)

# The binary seeds (CDR samples, MCAP files, a small library): `make fuzz_make_seeds &&
# <build>/fuzz/fuzz_make_seeds` rewrites them under tests/fuzz/corpus. Not built by default.
if(TARGET mav_introspection AND TARGET mav_mcap AND TARGET mav_planner_core)
  add_executable(fuzz_make_seeds EXCLUDE_FROM_ALL make_seeds.cpp)
  target_link_libraries(fuzz_make_seeds PRIVATE mav_idl mav_introspection mav_mcap mav_planner_core opencv_imgcodecs)
  target_include_directories(fuzz_make_seeds PRIVATE ${MAV_FUZZ_DIR} ${CMAKE_SOURCE_DIR}/tests/support)
  target_compile_definitions(fuzz_make_seeds PRIVATE MAV_FUZZ_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  set_target_properties(fuzz_make_seeds PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${MAV_FUZZ_BIN_DIR})
endif()
