#pragma once
// The trajectory-tracking controller of the vehicle (seed Sec. V-A and V-C): pure pursuit picks
// the reference on the planner's trajectory, an LQR on the learned world-frame model (Eq. 7, 10)
// drives the error to it, the online wind bias (Eq. 9) is fed forward, and a failsafe brakes and
// hovers when the trajectory or the state goes stale.
//
// One step, at the model's rate (revise() re-runs 2-5 between two steps for a new trajectory):
//   1. wind: e = x(t) - (A x(t-1) + B u(t-1)) into the WindEstimator (when the previous state
//      is exactly one model step old);
//   2. reference: pure pursuit carrot c (lookahead L) on the trajectory; reference velocity
//      v_ref = s_plan * unit(c - p) (steer towards the carrot at the planned speed) and a position
//      error that is zero while the carrot is L away, e_p = -(|c - p| - L)+ unit(c - p), i.e. only
//      the excess distance pulls (an LQR position error of L would make it overspeed by
//      K_p L / K_v); s_plan is capped at sqrt(2 end_decel r) with r the arc length left, so the
//      vehicle slows down into the last point. Past the end: e_p = p - p_end, v_ref = 0;
//   3. steady input: u_ss solves the velocity and yaw rows of x_ref = A x_ref + B u_ss + w,
//      i.e. it holds the reference velocity against the model's drag and the wind bias w;
//   4. u = u_ss - K e (e = x - x_ref, yaw wrapped), tilt magnitude <= max_tilt_rad, tilt change
//      <= max_tilt_rate_radps dt, |yaw rate| <= max_yaw_rate_radps;
//   5. world tilts -> body roll/pitch at the current yaw; climb rate = k_z (z_ref - z), clamped.
// The model is flown position-invariant (LinearModel::position_invariant): the LQR, the steady
// input and the wind bias all use A with its x, y columns set to e_x, e_y. A learned position
// coefficient (an artefact of the identification flight's position feedback) would otherwise be
// a force that grows with the distance from where the model was learned: u_ss = B^-1 (I - A) x_ref
// then commands more tilt the further the vehicle flies, the wind bias absorbs it only while it
// is applied, and once the bias gate opens (a gust, a brake) the vehicle runs at twice the
// reference speed with the tilt saturated.
// Failsafe: no accepted trajectory younger than trajectory_timeout_s -> kBraking (v_ref = 0,
// no position pull) until the speed is below brake_done_speed_mps -> kHolding at the position
// where braking ended (or after max_brake_s, so that a wind cannot make it drift forever). A state older than state_timeout_s (or none) -> kNoState: level hover
// command (zero tilt, zero yaw rate, zero climb), the autopilot's own safe set-point. A newly
// accepted trajectory resumes kTracking.
#include <cstdint>
#include <optional>
#include <string>

#include "mav_config/config.hpp"
#include "mav_controller/linear_model.hpp"
#include "mav_controller/lqr.hpp"
#include "mav_controller/pure_pursuit.hpp"
#include "mav_controller/trajectory_check.hpp"
#include "mav_controller/types.hpp"
#include "mav_controller/wind_estimator.hpp"

namespace mav::controller {

struct ControllerOptions {
  /// LQR weights (Eq. 10), diagonals of Q over [x, y, vx, vy, yaw] and R over [roll_w, pitch_w, yaw_rate].
  StateVector q_diag = (StateVector() << 2.0, 2.0, 4.0, 4.0, 2.0).finished();
  InputVector r_diag = (InputVector() << 40.0, 40.0, 1.0).finished();
  /// Refuse a gain whose closed loop has an eigenvalue modulus at or above this.
  double max_spectral_radius = 0.999;
  /// Pure-pursuit lookahead, m.
  double lookahead_m = 1.0;
  /// Command limits.
  double max_tilt_rad = 0.35;
  double max_tilt_rate_radps = 3.0;
  double max_yaw_rate_radps = 1.0;
  /// Height: climb rate = climb_gain_per_s (z_ref - z), |climb| <= max_climb_rate_mps.
  double climb_gain_per_s = 1.0;
  double max_climb_rate_mps = 1.0;
  /// Failsafe.
  double trajectory_timeout_s = 1.0;
  double state_timeout_s = 0.25;
  double brake_done_speed_mps = 0.15;
  /// Braking also ends after this long (in a wind the speed may never drop below the threshold
  /// without the position pull of kHolding), s.
  double max_brake_s = 2.0;
  /// Approaching the end of a trajectory the reference speed follows sqrt(2 a r) (r the arc length
  /// left), so the vehicle stops at the last point instead of overshooting it, m/s^2.
  double end_decel_mps2 = 1.0;
  /// Feed the wind bias forward (false: estimate it, but fly the original model).
  bool wind_correction = true;
  /// The node flies a trajectory that arrives between two grid steps at once (revise()) instead
  /// of at the next step: up to one model step less camera -> command latency.
  bool revise_on_trajectory = true;
  WindEstimatorOptions wind;            ///< key `wind:`
  TrajectoryCheckOptions trajectory;    ///< key `trajectory:`

  /// Throws config::ConfigError naming the key and its allowed range.
  void validate() const;
  static ControllerOptions from_config(const config::Node& node);
};

enum class ControllerMode { kNoState, kTracking, kBraking, kHolding };
std::string to_string(ControllerMode mode);

enum class StateUpdateStatus { kOk, kNonFinite, kInvalid, kOutOfOrder };

struct ControlOutput {
  AttitudeCommandOut command;
  ControllerMode mode = ControllerMode::kNoState;
  bool step_accepted = true;          ///< false: t_ns not after the previous step (nothing computed)
  InputVector u_world = InputVector::Zero();  ///< the world-frame command sent (the flight log's u)
  InputVector u_steady = InputVector::Zero(); ///< its steady-input (feed-forward) part, before the limits
  StateVector x = StateVector::Zero();        ///< the state used
  StateVector x_ref = StateVector::Zero();
  StateVector error = StateVector::Zero();    ///< x - x_ref as the LQR saw it
  PursuitPoint pursuit;                       ///< valid in kTracking
  WindEstimateOut wind;
  bool saturated = false;
};

class Controller {
 public:
  /// Validates the options and the model, takes its position-invariant form (model() returns
  /// that), designs the LQR gain; throws config::ConfigError for
  /// bad options or model, LqrError for a closed loop that is not stable (refused), and
  /// WindEstimator's errors for a model without calm-air statistics.
  Controller(const LinearModel& model, const ControllerOptions& options);

  StateUpdateStatus on_state(const VehicleStateInput& state);
  /// Checks the trajectory against the latest state (trajectory_check.hpp); accepted ones
  /// replace the current one, refused ones are counted and the last good one is kept.
  TrajectoryCheck on_trajectory(const Trajectory& trajectory);
  /// One control step at t_ns, on the model's grid (every dt).
  ControlOutput step(std::int64_t t_ns);
  /// A revision of the current grid interval at t_ns (last step < t_ns < last step + dt), for a
  /// trajectory accepted since: the same command law on it now instead of at the next grid
  /// step, so a new plan reaches the vehicle without waiting up to one model step (half of the
  /// camera -> command latency's spread). The wind estimator is not stepped; the input the
  /// model is credited with for the interval (Eq. 9's u(t)) becomes the time-weighted mean of
  /// the commands flown in it: the model holds u over dt, and to first order the state change
  /// is linear in its integral. step_accepted is false (nothing to send) outside the
  /// interval, without a fresh trajectory and state, or before the first command.
  ControlOutput revise(std::int64_t t_ns);

  /// The input the model is credited with for the grid interval that began at the last step:
  /// that step's u, or with revisions the time-weighted mean of the commands flown in it
  /// (what a flight log for the identification must record for the interval).
  const InputVector& credited_input() const { return prev_u_; }
  /// A trajectory was accepted since the last step or revision (revise() would fly it).
  bool revision_due() const { return trajectory_since_command_; }
  ControllerMode mode() const { return mode_; }
  const LqrDesign& lqr() const { return lqr_; }
  const LinearModel& model() const { return model_; }
  const WindEstimator& wind_estimator() const { return wind_; }
  const ControllerOptions& options() const { return options_; }
  std::uint64_t rejected_trajectories() const { return rejected_trajectories_; }
  std::uint64_t rejected_states() const { return rejected_states_; }
  TrajectoryRejection last_rejection() const { return last_rejection_; }
  const std::optional<Trajectory>& trajectory() const { return trajectory_; }
  /// Where kHolding holds (valid in kHolding).
  const Eigen::Vector3d& hold_position_w_m() const { return hold_pos_w_m_; }

 private:
  InputVector steady_input(const StateVector& x_ref, const StateVector& w) const;
  /// Failsafe transitions at t_ns (trajectory timeout, braking done).
  void update_mode(std::int64_t t_ns, const VehicleStateInput& s);
  /// Steps 2-5 for the current mode; fills `out`'s command and diagnostics, returns u.
  InputVector command(const VehicleStateInput& s, const StateVector& x, double since_last_command_s, ControlOutput& out);

  LinearModel model_;
  ControllerOptions options_;
  LqrDesign lqr_;
  Eigen::Matrix3d B_rows_inv_;  ///< inverse of B's vx, vy, yaw rows (steady input)
  WindEstimator wind_;

  std::optional<VehicleStateInput> state_;
  std::optional<Trajectory> trajectory_;
  bool trajectory_fresh_ = false;  ///< accepted and not yet timed out
  bool trajectory_since_command_ = false;  ///< accepted after the last step or revision
  std::size_t pursuit_hint_ = 0;
  ControllerMode mode_ = ControllerMode::kNoState;
  Eigen::Vector3d hold_pos_w_m_ = Eigen::Vector3d::Zero();
  double hold_yaw_rad_ = 0.0;
  std::int64_t brake_start_t_ns_ = 0;

  bool have_step_ = false;
  std::int64_t last_step_t_ns_ = 0;
  // The previous step's state and command, for the wind estimator's one-step error.
  bool have_prev_ = false;
  std::int64_t prev_state_t_ns_ = 0;
  StateVector prev_x_ = StateVector::Zero();
  InputVector prev_u_ = InputVector::Zero();
  InputVector last_u_ = InputVector::Zero();
  std::int64_t last_u_t_ns_ = 0;  ///< when last_u_ was sent (grid step or revision)
  // The commands flown in the current grid interval (revise()): the integral up to the start
  // of the current segment, and that segment's start and command.
  InputVector interval_u_integral_s_ = InputVector::Zero();
  std::int64_t segment_start_t_ns_ = 0;
  InputVector segment_u_ = InputVector::Zero();

  std::uint64_t rejected_trajectories_ = 0, rejected_states_ = 0;
  TrajectoryRejection last_rejection_ = TrajectoryRejection::kNone;
};

}  // namespace mav::controller
