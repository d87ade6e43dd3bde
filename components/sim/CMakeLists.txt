# sim: the simulator's physics, kept DDS-free so it is unit-tested alone. mav_sim_core holds the
# quad-rotor rigid body with its simulated autopilot's inner loops, the command guard (lost-link
# behaviour), the wind (mean + gust bursts + Dryden turbulence) and the safety pilot who takes
# over before a crash (seed Sec. VI-C interventions).
mav_add_library(mav_sim_core
  SOURCES
    src/attitude_setpoint.cpp
    src/quadrotor_params.cpp
    src/inner_loop.cpp
    src/quadrotor.cpp
    src/autopilot_guard.cpp
    src/gusts.cpp
    src/dryden.cpp
    src/wind.cpp
    src/safety_pilot.cpp
    src/simulation.cpp
    src/lockstep_ledger.cpp
  DEPS mav_config mav_common mav_world_core Eigen3::Eigen)

# The node: build/bin/mav_sim.
mav_add_component(sim SOURCES node/sim_node.cpp node/sim_msgs.cpp node/sim_node_options.cpp DEPS mav_sim_core)
target_include_directories(mav_sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/node)

if(MAV_BUILD_TESTS)
  mav_add_test(sim_quadrotor_test SOURCES tests/quadrotor_test.cpp DEPS mav_sim_core LABELS unit)
  mav_add_test(sim_guard_test SOURCES tests/autopilot_guard_test.cpp DEPS mav_sim_core LABELS unit)
  mav_add_test(sim_wind_test SOURCES tests/wind_test.cpp DEPS mav_sim_core LABELS unit)
  mav_add_test(sim_simulation_test SOURCES tests/simulation_test.cpp DEPS mav_sim_core LABELS unit)
  mav_add_test(sim_lockstep_ledger_test SOURCES tests/lockstep_ledger_test.cpp DEPS mav_sim_core LABELS unit)
  mav_add_test(sim_safety_pilot_test SOURCES tests/safety_pilot_test.cpp DEPS mav_sim_core LABELS unit TIMEOUT 60)
endif()
