#pragma once
// The commanded speed of the first seconds of a flight. A monocular VO sees depth only once the
// vehicle has moved (parallax): its first depth maps are nearly empty, and a planner that reads
// empty space as free flew into the first trees at full speed (3 m/s in the densest forest: a
// safety-pilot intervention in the first 10 s in 7 of the 8 flights of seeds 104-105, every
// mode, docs/results.md). So the planner starts slowly and speeds up as the map fills; a tree
// straight ahead, at the focus of expansion, is the last to get depth.
namespace mav::planner {

struct TakeoffRamp {
  /// Speed of the first plan, m/s, (0, 10].
  double start_speed_mps = 0.75;
  /// Time over which the speed rises linearly to the cruise speed, s, [0, 600]; 0 = no ramp.
  double ramp_s = 8.0;

  /// Throws std::invalid_argument naming the field and its range.
  void validate() const;
};

/// The speed to plan with `elapsed_s` after the first plan: start_speed_mps rising linearly to
/// cruise_mps over ramp_s, never above cruise_mps. A negative or NaN elapsed_s gives the start
/// speed; ramp_s 0 gives cruise_mps at once.
double takeoff_speed_mps(const TakeoffRamp& ramp, double cruise_mps, double elapsed_s);

}  // namespace mav::planner
