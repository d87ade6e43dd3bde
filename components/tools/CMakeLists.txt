# The `mav` command-line tool: launch, topic list/hz/echo, bench, dataset, eval, fly.
# The flight reports and the campaign's arithmetic are a pure library of their own (unit-tested
# without DDS): campaign file, pooling, Fig. 6 example frames, the HTML report.
mav_add_library(mav_tools_reports
  SOURCES src/campaign.cpp src/flight_frames.cpp src/flight_report.cpp
  DEPS mav_config mav_evaluation_core mav_files mav_sensors_core nlohmann_json::nlohmann_json opencv_imgcodecs opencv_imgproc)
target_include_directories(mav_tools_reports PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)

add_executable(mav
  src/bag_command.cpp
  src/bench_base_station.cpp
  src/bench_command.cpp
  src/bench_flight_software.cpp
  src/bench_link.cpp
  src/config_path.cpp
  src/dataset_command.cpp
  src/eval_command.cpp
  src/eval_estimator_command.cpp
  src/eval_flight_command.cpp
  src/eval_imu_command.cpp
  src/eval_vo_command.cpp
  src/eval_wind_command.cpp
  src/eval_faults_command.cpp
  src/fault_injector.cpp
  src/fault_watch.cpp
  src/garbage_injector.cpp
  src/flight_watch.cpp
  src/fly_command.cpp
  src/mission_command.cpp
  src/mission_files.cpp
  src/mission_flight.cpp
  src/mission_spec.cpp
  src/planner_command.cpp
  src/record_command.cpp
  src/replay_command.cpp
  src/security_command.cpp
  src/sysid_command.cpp
  src/main.cpp
  src/stop_signal.cpp
  src/tool_participant.cpp
  src/topic_command.cpp
  src/vo_sequence.cpp)
target_link_libraries(mav PRIVATE mav_tools_reports mav_msgconv mav_runtime mav_runtime_bench mav_introspection mav_launch mav_sensors_core mav_sim_core mav_world_core
                      mav_evaluation_core mav_geometry_core mav_controller_eval mav_direct_vo_core mav_direct_vo_sim mav_planner_core mav_mapper_sim mav_state_estimator_eval mav_security
                      mav_files mav_mcap mav_topic_recorder nlohmann_json::nlohmann_json CLI11::CLI11 yaml-cpp)


if(MAV_BUILD_TESTS)
  mav_add_test(tools_reports_test SOURCES tests/reports_test.cpp DEPS mav_tools_reports LABELS unit)
endif()
