# controller: trajectory tracking on a learned model (seed Sec. V-A, V-C, Eq. 7-10).
# mav_controller_core is the pure library the node runs (Eigen + mav_config only): the model and
# its identification, the DARE/LQR, the wind bias, pure pursuit, trajectory checks, the failsafe
# and the controller step. mav_controller_eval flies it in the simulator for sysid and the wind
# and tracking evaluations (offline tools and tests only; never linked into the node).
mav_add_library(mav_controller_core
  SOURCES
    src/types.cpp
    src/linear_model.cpp
    src/flight_log.cpp
    src/sysid.cpp
    src/lqr.cpp
    src/wind_estimator.cpp
    src/pure_pursuit.cpp
    src/trajectory_check.cpp
    src/controller.cpp
    src/step_benchmark.cpp
  DEPS mav_config mav_files Eigen3::Eigen)

mav_add_library(mav_controller_eval
  SOURCES
    eval/sim_loop.cpp
    eval/excitation.cpp
    eval/course.cpp
    eval/wind_eval.cpp
    eval/receding_horizon.cpp
  DEPS mav_controller_core mav_sim_core mav_world_core mav_common)

# The node: build/bin/mav_controller.
mav_add_component(controller SOURCES node/controller_node.cpp node/controller_msgs.cpp node/controller_node_options.cpp DEPS mav_controller_core)
target_include_directories(mav_controller PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/node)

if(MAV_BUILD_TESTS)
  mav_add_test(controller_lqr_test SOURCES tests/lqr_test.cpp DEPS mav_controller_core LABELS unit TIMEOUT 60)
  mav_add_test(controller_model_test SOURCES tests/model_test.cpp DEPS mav_controller_core LABELS unit TIMEOUT 60)
  mav_add_test(controller_sysid_test SOURCES tests/sysid_test.cpp DEPS mav_controller_core LABELS unit TIMEOUT 60)
  mav_add_test(controller_wind_test SOURCES tests/wind_estimator_test.cpp DEPS mav_controller_core LABELS unit TIMEOUT 60)
  mav_add_test(controller_pursuit_test SOURCES tests/pure_pursuit_test.cpp tests/trajectory_check_test.cpp
               DEPS mav_controller_core LABELS unit TIMEOUT 60)
  mav_add_test(controller_step_test SOURCES tests/controller_test.cpp DEPS mav_controller_core LABELS unit TIMEOUT 60)
  mav_add_test(controller_eval_test SOURCES tests/eval_test.cpp DEPS mav_controller_eval LABELS unit TIMEOUT 120)
endif()

