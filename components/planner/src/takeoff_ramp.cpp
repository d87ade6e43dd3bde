#include "mav_planner/takeoff_ramp.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mav::planner {

void TakeoffRamp::validate() const {
  if (!(start_speed_mps > 0.0 && start_speed_mps <= 10.0)) {
    throw std::invalid_argument("TakeoffRamp: start_speed_mps " + std::to_string(start_speed_mps) + " outside (0, 10]");
  }
  if (!(ramp_s >= 0.0 && ramp_s <= 600.0)) {
    throw std::invalid_argument("TakeoffRamp: ramp_s " + std::to_string(ramp_s) + " outside [0, 600]");
  }
}

double takeoff_speed_mps(const TakeoffRamp& ramp, double cruise_mps, double elapsed_s) {
  const double start = std::min(ramp.start_speed_mps, cruise_mps);
  if (ramp.ramp_s <= 0.0) return cruise_mps;
  if (!std::isfinite(elapsed_s)) return start;
  const double f = std::clamp(elapsed_s / ramp.ramp_s, 0.0, 1.0);
  return start + (cruise_mps - start) * f;
}

}  // namespace mav::planner
