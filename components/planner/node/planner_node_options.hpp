#pragma once
// The planner node's options (config/planner/*.yaml): the scoring options (key `planner:`), the
// library file, the comparison mode of Fig. 9, the goal, the flight height and how old the
// inputs may be.
#include <string>

#include <Eigen/Core>

#include "mav_config/config.hpp"
#include "mav_planner/planner.hpp"
#include "mav_planner/takeoff_ramp.hpp"

namespace mav::planner {

struct PlannerNodeOptions {
  PlannerOptions planner;
  /// The trajectory library (mav planner library --out FILE); relative paths from the source tree.
  std::string library_file = "config/planner/library.txt";
  /// Fig. 9's comparison: "multi" (the three hypotheses, the seed's method), "single" (the mean
  /// map only), "reactive" (the mean map of the latest depth map only: the mapper runs with
  /// memory off), "oracle" (the simulator's true depth: the mapper runs with input truth).
  /// single and reactive score one map, the oracle the three true-depth maps as multi does; the
  /// mapper's own config makes them what they are, and the planner checks that the maps it gets
  /// agree (a reactive planner on remembering maps is a configuration error, logged and counted).
  std::string mode = "multi";
  /// Where the vehicle is going, world frame, m (the goal lies beyond the forest).
  Eigen::Vector2d goal_w_m = Eigen::Vector2d(420.0, 0.0);
  /// Within this horizontal distance of the goal the vehicle stops there, m.
  double goal_tolerance_m = 2.0;
  /// Height the trajectories are flown at, world frame, m (the simulator starts 1.5 m above
  /// the ground at the origin).
  double height_w_m = 1.5;
  /// An obstacle map older than the newest state by more than this is stale: dropped, s.
  double max_map_age_s = 1.0;
  /// No state this fresh when a map arrives: no plan (the controller's own failsafe then
  /// brakes), s.
  double state_timeout_s = 0.5;
  /// Below this speed the library is laid along the yaw, above it along the velocity, m/s.
  double heading_from_velocity_above_mps = 0.5;
  /// With no new obstacle map for this long, plan again on the last one from the newest state,
  /// s (0: plan on maps only). The trajectory stream is then the vehicle's sign that the base
  /// station and the link are alive even while the VO re-initialises: the controller brakes on
  /// a short trajectory timeout only when the link (or the planner) is gone (lossy-link issue).
  double replan_period_s = 0.1;
  /// Planning again on the last map stops once the vehicle has moved this far from where that
  /// map was made, m: a map stays good while the vehicle is inside what it saw (a braked vehicle
  /// after a link outage, whose monocular VO needs motion to see depth again, flies off on it),
  /// and a vehicle that flew this far without new depth is flying blind.
  double max_map_travel_m = 3.0;
  /// ... or once that map is this old, s (a backstop).
  double max_last_map_age_s = 10.0;
  /// The speed of the first plans and how fast it rises to planner.speed_mps (key `takeoff:`
  /// with start_speed_mps, ramp_s), from the first plan of this process on.
  TakeoffRamp takeoff;

  /// Keys planner, library, mode, goal_w_m, goal_tolerance_m, height_w_m, max_map_age_s,
  /// state_timeout_s, heading_from_velocity_above_mps, replan_period_s, max_map_travel_m,
  /// max_last_map_age_s, takeoff; unknown keys refused. Relative library
  /// paths are resolved against source_dir.
  static PlannerNodeOptions from_config(const config::Node& node, const std::string& source_dir);
  /// Sets the mode and the hypotheses it scores (multi: three; the baselines: the mean map).
  void set_mode(const std::string& mode_name);
};

}  // namespace mav::planner
