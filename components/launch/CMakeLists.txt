mav_add_library(mav_launch
  SOURCES src/deploy_file.cpp src/launch_plan.cpp src/line_buffer.cpp src/stop_signals.cpp
          src/child_process.cpp src/supervisor.cpp src/launch_command.cpp
  DEPS mav_config mav_link CLI11::CLI11)

if(MAV_BUILD_TESTS)
  mav_add_test(launch_test
    SOURCES tests/deploy_file_test.cpp tests/launch_plan_test.cpp tests/line_buffer_test.cpp
            tests/launch_command_test.cpp
    DEPS mav_launch LABELS unit)

  # A stand-in component for the supervisor tests: prints lines, crashes on demand, obeys or
  # ignores SIGTERM. Kept out of bin/ so it is never mistaken for a real component.
  add_executable(launch_test_child tests/launch_test_child.cpp)
  set_target_properties(launch_test_child PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

  mav_add_test(launch_integration_test
    SOURCES tests/supervisor_test.cpp tests/launch_run_test.cpp
    DEPS mav_launch LABELS integration TIMEOUT 60)
  add_dependencies(launch_integration_test launch_test_child)
  target_compile_definitions(launch_integration_test PRIVATE
    MAV_LAUNCH_TEST_CHILD="$<TARGET_FILE:launch_test_child>")
endif()
