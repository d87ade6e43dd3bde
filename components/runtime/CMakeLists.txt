# The link model and host blocks: pure (no Fast DDS), so the launcher can validate --link specs
# without linking the middleware.
mav_add_library(mav_link SOURCES src/link_emulation.cpp src/link_hosts.cpp)

# The runtime every node shares: the only code that includes Fast DDS headers (besides the
# generated types). Participants and QoS from XML, typed publish/subscribe, component
# lifecycle, clocks, logging.
add_library(mav_runtime STATIC
  src/clock.cpp
  src/component.cpp
  src/counters.cpp
  src/link_emulation_transport.cpp
  src/log.cpp
  src/lockstep_member.cpp
  src/loopback_transports.cpp
  src/participant.cpp
  src/paths.cpp
  src/process_stats.cpp
  src/qos_profiles.cpp
  src/rate_meter.cpp
  src/raw_pubsub.cpp
  src/security_properties.cpp
  src/sharded_pubsub.cpp
  src/topics.cpp
  src/transport.cpp
  src/validators.cpp)
target_include_directories(mav_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                       PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(mav_runtime PUBLIC mav_config mav_idl mav_link mav_link_fec fastrtps fastcdr Threads::Threads CLI11::CLI11
                                  PRIVATE tinyxml2 mav_security mav_files)
target_compile_definitions(mav_runtime PRIVATE MAV_SOURCE_DIR_PATH="${CMAKE_SOURCE_DIR}")

if(MAV_BUILD_TESTS)
  mav_add_test(runtime_unit_test SOURCES tests/runtime_unit_test.cpp DEPS mav_runtime LABELS unit)
  mav_add_test(rate_meter_test SOURCES tests/rate_meter_test.cpp DEPS mav_runtime LABELS unit)
  mav_add_test(runtime_link_emulation_test SOURCES tests/link_emulation_test.cpp tests/link_hosts_test.cpp
               DEPS mav_link LABELS unit)
  # Two participants on different hosts over every transport, and the emulated link's effects.
  mav_add_test(runtime_transport_test SOURCES tests/transport_swap_test.cpp DEPS mav_runtime
               LABELS integration TIMEOUT 60)
  # Erasure-coded frames between two participants across the emulated link.
  mav_add_test(sharded_pubsub_test SOURCES tests/sharded_pubsub_test.cpp DEPS mav_runtime
               LABELS integration TIMEOUT 90)
endif()

# Latency of the wrappers against raw Fast DDS calls (`mav bench dds`).
add_library(mav_runtime_bench STATIC bench/dds_latency.cpp)
target_include_directories(mav_runtime_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/bench
                                             PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(mav_runtime_bench PUBLIC mav_runtime PRIVATE tinyxml2)
