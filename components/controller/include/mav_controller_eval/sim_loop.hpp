#pragma once
// The controller's offline evaluations in the simulator (DDS-free): the truth stands in for the
// state estimate, the command goes straight to the simulated autopilot, at a fixed control rate.
//
//   run_excitation  - calm-air identification flight (PRBS-like tilts and yaw rates around hover)
//                     -> the training log for sysid (seed Eq. 8), reproducible from a seed;
//   fly_course      - a fixed course of 5 m segments flown with pure pursuit + LQR in a chosen
//                     wind, with or without the wind feed-forward (cross-track RMSE);
//   wind_evaluation - the one-step predictions of the original and the wind-corrected model
//                     (Eq. 7 vs Eq. 9) on a windy course flight (seed Fig. 8b/8c).
#include <cstdint>
#include <string>
#include <vector>

#include "mav_controller/controller.hpp"
#include "mav_controller/flight_log.hpp"
#include "mav_sim/simulation.hpp"

namespace mav::controller::eval {

/// A flat world without trees (the evaluations are about control, not avoidance).
world::Forest empty_forest();
/// The model state from the truth (yaw from R_world_body = Rz Ry Rx).
VehicleStateInput state_from_truth(const sim::TruthSample& truth);
/// The controller's command as the simulated autopilot's set-point (field for field).
sim::AttitudeSetpoint to_setpoint(const AttitudeCommandOut& command);

struct ExcitationOptions {
  std::uint64_t seed = 1;
  double duration_s = 300.0;
  double control_rate_hz = 20.0;
  double tilt_amplitude_rad = 0.12;      ///< world-frame tilt excitation, uniform in +-
  double yaw_rate_amplitude_radps = 0.8;
  double hold_min_s = 0.1;               ///< each excitation level is held for a uniform time
  double hold_max_s = 1.0;
  /// Weak hover-keeping feedback added to the excitation (keeps the speed in the linear range):
  /// tilt = -k_v v - k_p p (world frame, sign per axis as in types.hpp).
  double velocity_feedback_rad_per_mps = 0.06;
  double position_feedback_rad_per_m = 0.02;
  double height_m = 1.5;
};

/// Flies the excitation in calm air; one sample per control step (x(t), u(t)).
std::vector<FlightSample> run_excitation(const ExcitationOptions& options);

/// Wind of the evaluations: 3 m/s mean (crosswind to the course, world +y by default) and gust
/// bursts of 2 m/s peak from any direction (sim::GustOptions).
sim::WindOptions eval_wind(std::uint64_t seed, const Eigen::Vector3d& mean_world_mps = Eigen::Vector3d(0.0, 3.0, 0.0),
                           double gust_amplitude_mps = 2.0, double gust_rate_per_s = 0.1);

/// The fixed course: `segments` straight segments of segment_length_m, turning alternately
/// +turn and -turn at each corner (a zig-zag along world +x), points every 0.5 m, timed at
/// speed_mps, yaw along each segment, at height_m from the start (0, 0).
Trajectory make_course(int segments = 12, double segment_length_m = 5.0, double turn_rad = 0.5236,
                       double speed_mps = 1.5, double height_m = 1.5);

struct CourseStep {
  std::int64_t t_ns = 0;
  StateVector x = StateVector::Zero();
  InputVector u = InputVector::Zero();
  WindEstimateOut wind;            ///< the estimate u was computed with
  double cross_track_m = 0.0;      ///< distance to the course polyline
  Eigen::Vector3d wind_true_world_mps = Eigen::Vector3d::Zero();
  ControllerMode mode = ControllerMode::kNoState;
};

struct CourseResult {
  std::vector<CourseStep> steps;
  double rmse_m = 0.0;        ///< cross-track RMSE from the start until the end is reached
  double max_error_m = 0.0;
  double duration_s = 0.0;
  bool completed = false;     ///< reached within 0.5 m of the end before the time limit
  std::uint64_t contacts = 0;
};

struct CourseOptions {
  double control_rate_hz = 20.0;
  double time_limit_s = 120.0;
  /// The course is re-sent (new stamp) this often, as the planner does (>= 10 Hz: the controller
  /// brakes after trajectory_timeout_s, 0.35 s in config/controller/controller.yaml, without one).
  double trajectory_period_s = 0.1;
  sim::WindOptions wind;              ///< calm by default
};

/// Flies the course with the controller built from (model, controller options).
CourseResult fly_course(const LinearModel& model, const ControllerOptions& controller, const Trajectory& course,
                        const CourseOptions& options);

/// One-step prediction errors of the original model (Eq. 7) and the wind-corrected one (Eq. 9).
struct WindEvalRow {
  std::int64_t t_ns = 0;
  StateVector error_original = StateVector::Zero();   ///< x(t+1) - (A x + B u)
  StateVector error_corrected = StateVector::Zero();  ///< x(t+1) - (A x + B u + w(t))
  StateVector bias = StateVector::Zero();             ///< w(t) as estimated (applied or not)
  bool applied = false;
  Eigen::Vector3d wind_true_world_mps = Eigen::Vector3d::Zero();
};

struct WindEvalResult {
  std::vector<WindEvalRow> rows;
  StateVector mean_error_original = StateVector::Zero();
  StateVector mean_error_corrected = StateVector::Zero();
  StateVector rms_error_original = StateVector::Zero();
  StateVector rms_error_corrected = StateVector::Zero();
  /// Fraction of all samples where the corrected prediction is better: its error norm over
  /// (x, y, vx, vy), each normalised by the calm-air error std, is smaller (ties - the bias not
  /// applied - count as not better).
  double fraction_better = 0.0;
  double fraction_applied = 0.0;
  /// The same per state (|e_corr,i| < |e_orig,i|).
  StateVector fraction_better_per_state = StateVector::Zero();
};

/// Scores the predictions along a flown course (needs the model's calm statistics).
WindEvalResult wind_evaluation(const LinearModel& model, const CourseResult& flight);

/// Writes the series as CSV (t_s, e_orig x5, e_corr x5, bias x5, applied, wind x3) for the plots.
void write_wind_eval_csv(const std::string& path, const WindEvalResult& result);

}  // namespace mav::controller::eval
