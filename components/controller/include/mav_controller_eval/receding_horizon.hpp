#pragma once
// A long receding-horizon flight in the simulator, the way the whole system flies (seed Sec. V-A):
// the planner's part is played by a fixed guide path, and every replan_period_s a fresh short
// trajectory (horizon_m, points every point_spacing_m, every point at speed_mps) is cut from it,
// starting at the vehicle's position, and handed to the controller. DDS-free, the truth stands in
// for the state estimate (as in sim_loop.hpp).
//
// It is the in-process reproduction of long closed-loop flights (minutes, 100+ m from the start),
// which fly_course (a 60 m course re-sent whole once a second) does not reach.
#include <cstdint>
#include <vector>

#include "mav_controller/controller.hpp"
#include "mav_sim/wind.hpp"

namespace mav::controller::eval {

/// The guide path: legs along world +x of straight_m, each followed by a leg of turn_leg_m at
/// +turn_rad, then -turn_rad, alternately (so the vehicle turns a lot but keeps going along +x),
/// points every 0.5 m at speed_mps, yaw along the path, at height_m, from (0, 0), until length_m.
Trajectory make_guide_path(double length_m = 250.0, double straight_m = 40.0, double turn_leg_m = 15.0,
                           double turn_rad = 0.8, double speed_mps = 1.5, double height_m = 1.5);

/// The simulator's wind of config/sim/sim.yaml: 0.5, 0.3 m/s mean and gust bursts of 1-3 m/s at
/// 0.1 /s from any direction.
sim::WindOptions deploy_wind(std::uint64_t seed = 3);

struct RecedingHorizonOptions {
  double control_rate_hz = 20.0;
  double duration_s = 120.0;
  double replan_period_s = 0.1;   ///< a fresh trajectory this often (the planner's ~10 Hz)
  double horizon_m = 5.0;         ///< its length along the guide path
  double point_spacing_m = 0.5;
  double speed_mps = 1.5;         ///< every point's velocity magnitude
  sim::WindOptions wind;          ///< calm by default
};

struct RecedingHorizonStep {
  std::int64_t t_ns = 0;
  StateVector x = StateVector::Zero();
  StateVector x_ref = StateVector::Zero();
  InputVector u = InputVector::Zero();          ///< world-frame command sent
  InputVector u_steady = InputVector::Zero();   ///< its steady-input (feed-forward) part
  WindEstimateOut wind;
  double speed_mps = 0.0;                       ///< horizontal speed, truth
  double ref_speed_mps = 0.0;                   ///< |v_ref|
  double cross_track_m = 0.0;                   ///< to the guide path
  bool saturated = false;
  ControllerMode mode = ControllerMode::kNoState;
  Eigen::Vector3d wind_true_world_mps = Eigen::Vector3d::Zero();
};

struct RecedingHorizonResult {
  std::vector<RecedingHorizonStep> steps;
  double distance_m = 0.0;          ///< along the guide path at the end
  double max_speed_mps = 0.0;       ///< after settle_s
  double mean_speed_mps = 0.0;      ///< after settle_s
  double rms_speed_error_mps = 0.0; ///< |v| - |v_ref| after settle_s, while tracking
  double fraction_applied = 0.0;    ///< of the steps with a full wind window
  double fraction_saturated = 0.0;
  std::uint64_t rejected_trajectories = 0;
  std::uint64_t contacts = 0;
};

/// Flies `guide` receding-horizon with the controller built from (model, controller) for
/// options.duration_s (or until the guide's end is within one horizon). Speed figures skip the
/// first settle_s. Throws std::invalid_argument for a control rate that does not divide the
/// simulator's truth rate or that is not the model's rate.
RecedingHorizonResult fly_receding_horizon(const LinearModel& model, const ControllerOptions& controller,
                                           const Trajectory& guide, const RecedingHorizonOptions& options,
                                           double settle_s = 5.0);

}  // namespace mav::controller::eval
