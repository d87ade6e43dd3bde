# Integration and end-to-end tests: real DDS participants on their own loopback domain.
add_library(mav_test_support INTERFACE)
target_include_directories(mav_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)

mav_add_test(pubsub_test SOURCES integration/pubsub_test.cpp DEPS mav_runtime mav_test_support
             LABELS integration TIMEOUT 120)
mav_add_test(idl_roundtrip_test SOURCES integration/idl_roundtrip_test.cpp
             DEPS mav_runtime mav_introspection mav_test_support LABELS integration TIMEOUT 180)
mav_add_test(cli_errors_test SOURCES integration/cli_errors_test.cpp DEPS mav_test_support
             LABELS integration TIMEOUT 120)
mav_add_test(vertical_slice_test SOURCES integration/vertical_slice_test.cpp
             DEPS mav_runtime mav_msgconv mav_sensors_core mav_test_support LABELS e2e TIMEOUT 180)
mav_add_test(sim_lockstep_test SOURCES integration/sim_lockstep_test.cpp DEPS mav_runtime mav_test_support
             LABELS integration TIMEOUT 180)
mav_add_test(sim_bad_command_test SOURCES integration/sim_bad_command_test.cpp DEPS mav_runtime mav_test_support
             LABELS integration TIMEOUT 120)
mav_add_test(eval_tools_test SOURCES integration/eval_tools_test.cpp DEPS mav_test_support nlohmann_json::nlohmann_json
             LABELS integration TIMEOUT 300)
mav_add_test(vehicle_flight_test SOURCES integration/vehicle_flight_test.cpp DEPS mav_runtime mav_test_support Eigen3::Eigen
             LABELS e2e TIMEOUT 180)
mav_add_test(controller_node_test SOURCES integration/controller_node_test.cpp DEPS mav_runtime mav_test_support
             LABELS integration TIMEOUT 120)
mav_add_test(direct_vo_node_test SOURCES integration/direct_vo_node_test.cpp
             DEPS mav_runtime mav_msgconv mav_sensors_core mav_test_support LABELS e2e TIMEOUT 180)
mav_add_test(planning_nodes_test SOURCES integration/planning_nodes_test.cpp
             DEPS mav_runtime mav_msgconv mav_test_support Eigen3::Eigen octomap LABELS integration TIMEOUT 120)
mav_add_test(mission_flight_test SOURCES integration/mission_flight_test.cpp
             DEPS mav_test_support nlohmann_json::nlohmann_json LABELS e2e TIMEOUT 240)
mav_add_test(bag_test SOURCES integration/bag_test.cpp
             DEPS mav_runtime mav_mcap mav_test_support nlohmann_json::nlohmann_json LABELS integration TIMEOUT 180)
mav_add_test(link_outage_flight_test SOURCES integration/link_outage_flight_test.cpp
             DEPS mav_test_support nlohmann_json::nlohmann_json LABELS e2e TIMEOUT 180)
mav_add_test(secured_flight_test SOURCES integration/secured_flight_test.cpp
             DEPS mav_test_support nlohmann_json::nlohmann_json LABELS e2e TIMEOUT 180)
mav_add_test(garbage_flight_test SOURCES integration/garbage_flight_test.cpp
             DEPS mav_test_support nlohmann_json::nlohmann_json LABELS e2e TIMEOUT 180)
mav_add_test(fault_flight_test SOURCES integration/fault_flight_test.cpp
             DEPS mav_test_support nlohmann_json::nlohmann_json LABELS e2e TIMEOUT 240)
if(TARGET mav_viewer)
  mav_add_test(viewer_test SOURCES integration/viewer_test.cpp
               DEPS mav_runtime mav_msgconv mav_test_support nlohmann_json::nlohmann_json opencv_imgcodecs opencv_imgproc
               LABELS integration TIMEOUT 420)
  add_dependencies(viewer_test mav_viewer)
endif()
mav_add_test(security_test SOURCES integration/security_test.cpp
             DEPS mav_runtime mav_security mav_test_support LABELS integration TIMEOUT 90)

# Flights that run several processes in (simulated) real time and count best-effort streams: run
# them alone, so a parallel test's load cannot make a loaded 2-core machine drop their samples.
set_tests_properties(sim_lockstep_test vehicle_flight_test vertical_slice_test direct_vo_node_test mission_flight_test
                     link_outage_flight_test fault_flight_test garbage_flight_test secured_flight_test bag_test
                     PROPERTIES RUN_SERIAL TRUE)

# Fuzz harnesses (issue 9): libFuzzer binaries with -DMAV_FUZZ=ON (clang), corpus replays otherwise.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/CMakeLists.txt)
  add_subdirectory(fuzz)
endif()
