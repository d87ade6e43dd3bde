# state_estimator: the vehicle's relative state from the downward camera's KLT flow, the IMU and
# the laser altimeter (seed Sec. V-B). mav_state_estimator_core is the DDS-free library (the node
# mav_state_estimator is written on top of it); mav_state_estimator_eval runs it on simulated
# flights (SimSensorSuite over a path_spec path) against the truth.
mav_add_library(mav_state_estimator_core
  SOURCES
    src/estimator_options.cpp
    src/so3.cpp
    src/flow_tracker.cpp
    src/flow_motion.cpp
    src/attitude_filter.cpp
    src/velocity_filter.cpp
    src/state_estimator.cpp
    src/state_checkpoint.cpp
  DEPS mav_config mav_files Eigen3::Eigen opencv_core opencv_imgproc opencv_video)

add_library(mav_state_estimator_eval STATIC eval/src/estimator_eval.cpp)
target_include_directories(mav_state_estimator_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/eval/include)
target_link_libraries(mav_state_estimator_eval PUBLIC mav_state_estimator_core mav_sensors_core mav_world_core)
set_target_properties(mav_state_estimator_eval PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(MAV_BUILD_TESTS)
  mav_add_test(state_estimator_options_test SOURCES tests/options_test.cpp DEPS mav_state_estimator_core
               LABELS unit TIMEOUT 60)
  mav_add_test(state_estimator_flow_test SOURCES tests/flow_test.cpp DEPS mav_state_estimator_core
               LABELS unit TIMEOUT 60)
  mav_add_test(state_estimator_filter_test SOURCES tests/filter_test.cpp DEPS mav_state_estimator_core
               LABELS unit TIMEOUT 60)
  mav_add_test(state_estimator_estimator_test SOURCES tests/estimator_test.cpp DEPS mav_state_estimator_core
               LABELS unit TIMEOUT 60)
  mav_add_test(state_estimator_checkpoint_test SOURCES tests/checkpoint_test.cpp DEPS mav_state_estimator_core
               LABELS unit TIMEOUT 30)
  mav_add_test(state_estimator_eval_test SOURCES tests/eval_test.cpp DEPS mav_state_estimator_eval
               LABELS unit TIMEOUT 120)
endif()

# The node: build/bin/mav_state_estimator.
mav_add_component(state_estimator SOURCES node/state_estimator_node.cpp node/estimator_node_options.cpp
                  DEPS mav_state_estimator_core mav_msgconv)
target_include_directories(mav_state_estimator PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/node)

if(MAV_BUILD_TESTS)
  target_link_libraries(state_estimator_flow_test PRIVATE mav_common)
  target_link_libraries(state_estimator_estimator_test PRIVATE mav_common)
endif()
