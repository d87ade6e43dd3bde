# The `mav` command-line tool: launch, topic list/hz/echo, bench, dataset, eval.
add_executable(mav
  src/bench_base_station.cpp
  src/bench_command.cpp
  src/bench_flight_software.cpp
  src/config_path.cpp
  src/dataset_command.cpp
  src/eval_command.cpp
  src/eval_estimator_command.cpp
  src/eval_imu_command.cpp
  src/eval_vo_command.cpp
  src/eval_wind_command.cpp
  src/fly_command.cpp
  src/mission_command.cpp
  src/mission_files.cpp
  src/mission_flight.cpp
  src/mission_spec.cpp
  src/planner_command.cpp
  src/sysid_command.cpp
  src/main.cpp
  src/stop_signal.cpp
  src/tool_participant.cpp
  src/topic_command.cpp
  src/vo_sequence.cpp)
target_link_libraries(mav PRIVATE mav_runtime mav_runtime_bench mav_introspection mav_launch mav_sensors_core mav_sim_core mav_world_core
                      mav_evaluation_core mav_geometry_core mav_controller_eval mav_direct_vo_core mav_direct_vo_sim mav_planner_core mav_mapper_sim mav_state_estimator_eval
                      nlohmann_json::nlohmann_json CLI11::CLI11 yaml-cpp)

