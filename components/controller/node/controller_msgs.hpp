#pragma once
// The controller node's wire messages as the controller library's inputs. Shared with the fuzz
// harness (tests/fuzz/fuzz_validators.cpp), which checks what the node checks on the same
// conversion.
#include "mav_controller/types.hpp"
#include "mav_planning.h"
#include "mav_state.h"

namespace mav::controller {

VehicleStateInput from_msg(const msg::VehicleState& m);
/// Every point as it came: the trajectory check (check_trajectory) judges them.
Trajectory from_msg(const msg::Trajectory& m);

}  // namespace mav::controller
