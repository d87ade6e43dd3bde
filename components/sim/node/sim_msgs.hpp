#pragma once
// The simulator node's attitude command message as the simulation's setpoint. Shared with the
// fuzz harness (tests/fuzz/fuzz_validators.cpp), which guards what the node guards.
#include "mav_control.h"
#include "mav_sim/attitude_setpoint.hpp"

namespace mav::sim {

/// The wire's enumerator values are cast as they are, unknown ones included: check_command
/// (autopilot_guard.hpp) refuses those.
AttitudeSetpoint to_setpoint(const msg::AttitudeCommand& c);

}  // namespace mav::sim
