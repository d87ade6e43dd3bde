#include "sim_msgs.hpp"

namespace mav::sim {

AttitudeSetpoint to_setpoint(const msg::AttitudeCommand& c) {
  AttitudeSetpoint s;
  s.roll_rad = c.roll_rad();
  s.pitch_rad = c.pitch_rad();
  s.yaw_mode = static_cast<YawMode>(c.yaw_mode());
  s.yaw_rad = c.yaw_rad();
  s.yaw_rate_radps = c.yaw_rate_radps();
  s.vertical_mode = static_cast<VerticalMode>(c.vertical_mode());
  s.climb_rate_mps = c.climb_rate_mps();
  s.thrust_normalised = c.thrust_normalised();
  return s;
}

}  // namespace mav::sim
