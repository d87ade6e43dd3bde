#include "mav_controller/controller.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

namespace mav::controller {

namespace {

constexpr const char* kOptionsName = "controller::ControllerOptions";

std::string num(double v) { return config::format_number(v); }

void check_range(const char* key, double v, double lo, double hi, bool lo_open = false) {
  config::check_in_range(kOptionsName, key, v, {lo, hi}, lo_open);
}

StateVector to_state(const std::vector<double>& v) {
  StateVector s;
  for (int i = 0; i < kStateDim; ++i) s(i) = v[static_cast<std::size_t>(i)];
  return s;
}

InputVector to_input(const std::vector<double>& v) {
  InputVector s;
  for (int i = 0; i < kInputDim; ++i) s(i) = v[static_cast<std::size_t>(i)];
  return s;
}

}  // namespace

std::string to_string(ControllerMode mode) {
  switch (mode) {
    case ControllerMode::kNoState: return "no_state";
    case ControllerMode::kTracking: return "tracking";
    case ControllerMode::kBraking: return "braking";
    case ControllerMode::kHolding: return "holding";
  }
  return "unknown";
}

void ControllerOptions::validate() const {
  for (int i = 0; i < kStateDim; ++i) {
    if (!(std::isfinite(q_diag(i)) && q_diag(i) >= 0.0 && q_diag(i) <= 1e9))
      throw config::ConfigError(kOptionsName, "q_diag[" + std::to_string(i) + "]", "a number in [0, 1e9]", num(q_diag(i)));
  }
  for (int i = 0; i < kInputDim; ++i) {
    if (!(std::isfinite(r_diag(i)) && r_diag(i) > 0.0 && r_diag(i) <= 1e9))
      throw config::ConfigError(kOptionsName, "r_diag[" + std::to_string(i) + "]", "a number in (0, 1e9]", num(r_diag(i)));
  }
  check_range("max_spectral_radius", max_spectral_radius, 0.0, 1.0, true);
  check_range("lookahead_m", lookahead_m, 0.0, 20.0, true);
  check_range("max_tilt_rad", max_tilt_rad, 0.0, 0.8, true);
  check_range("max_tilt_rate_radps", max_tilt_rate_radps, 0.0, 20.0, true);
  check_range("max_yaw_rate_radps", max_yaw_rate_radps, 0.0, 5.0, true);
  check_range("climb_gain_per_s", climb_gain_per_s, 0.0, 20.0);
  check_range("max_climb_rate_mps", max_climb_rate_mps, 0.0, 10.0, true);
  check_range("trajectory_timeout_s", trajectory_timeout_s, 0.0, 3600.0, true);
  check_range("state_timeout_s", state_timeout_s, 0.0, 60.0, true);
  check_range("brake_done_speed_mps", brake_done_speed_mps, 0.0, 5.0, true);
  check_range("max_brake_s", max_brake_s, 0.0, 60.0, true);
  check_range("end_decel_mps2", end_decel_mps2, 0.0, 20.0, true);
  wind.validate();
  trajectory.validate();
}

ControllerOptions ControllerOptions::from_config(const config::Node& node) {
  ControllerOptions o;
  if (node.is_null()) return o;
  node.reject_unknown_keys({"q_diag", "r_diag", "max_spectral_radius", "lookahead_m", "max_tilt_rad",
                            "max_tilt_rate_radps", "max_yaw_rate_radps", "climb_gain_per_s", "max_climb_rate_mps",
                            "trajectory_timeout_s", "state_timeout_s", "brake_done_speed_mps", "max_brake_s", "end_decel_mps2", "wind_correction", "revise_on_trajectory",
                            "wind", "trajectory"});
  std::vector<double> q(o.q_diag.data(), o.q_diag.data() + kStateDim);
  std::vector<double> r(o.r_diag.data(), o.r_diag.data() + kInputDim);
  o.q_diag = to_state(node.get_double_list("q_diag", q, kStateDim));
  o.r_diag = to_input(node.get_double_list("r_diag", r, kInputDim));
  for (int i = 0; i < kStateDim; ++i)
    if (!(o.q_diag(i) >= 0.0 && o.q_diag(i) <= 1e9)) node.fail("q_diag[" + std::to_string(i) + "]", "a number in [0, 1e9]", num(o.q_diag(i)));
  for (int i = 0; i < kInputDim; ++i)
    if (!(o.r_diag(i) > 0.0 && o.r_diag(i) <= 1e9)) node.fail("r_diag[" + std::to_string(i) + "]", "a number in (0, 1e9]", num(o.r_diag(i)));
  o.max_spectral_radius = node.get_double("max_spectral_radius", o.max_spectral_radius, {1e-6, 1.0});
  o.lookahead_m = node.get_double("lookahead_m", o.lookahead_m, {1e-3, 20.0});
  o.max_tilt_rad = node.get_double("max_tilt_rad", o.max_tilt_rad, {1e-3, 0.8});
  o.max_tilt_rate_radps = node.get_double("max_tilt_rate_radps", o.max_tilt_rate_radps, {1e-3, 20.0});
  o.max_yaw_rate_radps = node.get_double("max_yaw_rate_radps", o.max_yaw_rate_radps, {1e-3, 5.0});
  o.climb_gain_per_s = node.get_double("climb_gain_per_s", o.climb_gain_per_s, {0.0, 20.0});
  o.max_climb_rate_mps = node.get_double("max_climb_rate_mps", o.max_climb_rate_mps, {1e-3, 10.0});
  o.trajectory_timeout_s = node.get_double("trajectory_timeout_s", o.trajectory_timeout_s, {1e-3, 3600.0});
  o.state_timeout_s = node.get_double("state_timeout_s", o.state_timeout_s, {1e-3, 60.0});
  o.brake_done_speed_mps = node.get_double("brake_done_speed_mps", o.brake_done_speed_mps, {1e-3, 5.0});
  o.max_brake_s = node.get_double("max_brake_s", o.max_brake_s, {1e-3, 60.0});
  o.end_decel_mps2 = node.get_double("end_decel_mps2", o.end_decel_mps2, {1e-3, 20.0});
  o.wind_correction = node.get_bool("wind_correction", o.wind_correction);
  o.revise_on_trajectory = node.get_bool("revise_on_trajectory", o.revise_on_trajectory);
  o.wind = WindEstimatorOptions::from_config(node.child("wind", false));
  o.trajectory = TrajectoryCheckOptions::from_config(node.child("trajectory", false));
  o.validate();
  return o;
}

Controller::Controller(const LinearModel& model, const ControllerOptions& options)
    : model_(model.position_invariant()), options_(options), wind_(model_, options.wind) {
  options_.validate();
  model_.validate();
  lqr_ = design_lqr(model_.A, model_.B, options_.q_diag, options_.r_diag, options_.max_spectral_radius);
  Eigen::Matrix3d Br;
  Br.row(0) = model_.B.row(kVx);
  Br.row(1) = model_.B.row(kVy);
  Br.row(2) = model_.B.row(kYaw);
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(Br);
  if (!lu.isInvertible())
    throw LqrError("controller: B's vx, vy and yaw rows are singular: the model cannot hold a velocity (check the sysid)");
  B_rows_inv_ = lu.inverse();
}

StateUpdateStatus Controller::on_state(const VehicleStateInput& s) {
  StateUpdateStatus st = StateUpdateStatus::kOk;
  if (!s.pos_w_m.allFinite() || !s.vel_w_mps.allFinite() || !std::isfinite(s.yaw_rad)) st = StateUpdateStatus::kNonFinite;
  else if (!s.valid) st = StateUpdateStatus::kInvalid;
  else if (state_ && s.t_ns <= state_->t_ns) st = StateUpdateStatus::kOutOfOrder;
  if (st != StateUpdateStatus::kOk) {
    ++rejected_states_;
    return st;
  }
  state_ = s;
  state_->yaw_rad = wrap_angle_rad(s.yaw_rad);
  return st;
}

TrajectoryCheck Controller::on_trajectory(const Trajectory& t) {
  const Eigen::Vector3d pos = state_ ? state_->pos_w_m : Eigen::Vector3d::Constant(NAN);
  TrajectoryCheck c = check_trajectory(t, pos, trajectory_.has_value(), trajectory_ ? trajectory_->stamp_t_ns : 0,
                                       options_.trajectory);
  if (!c.ok()) {
    ++rejected_trajectories_;
    last_rejection_ = c.reason;
    return c;
  }
  trajectory_ = t;
  trajectory_fresh_ = true;
  trajectory_since_command_ = true;
  pursuit_hint_ = 0;
  return c;
}

InputVector Controller::steady_input(const StateVector& x_ref, const StateVector& w) const {
  const StateVector r = x_ref - model_.A * x_ref - w;
  return B_rows_inv_ * Eigen::Vector3d(r(kVx), r(kVy), r(kYaw));
}

ControlOutput Controller::step(std::int64_t t_ns) {
  ControlOutput out;
  if (have_step_ && t_ns <= last_step_t_ns_) {
    out.step_accepted = false;
    out.mode = mode_;
    out.command.t_ns = t_ns;
    out.wind = wind_.estimate();
    return out;
  }
  have_step_ = true;
  last_step_t_ns_ = t_ns;
  trajectory_since_command_ = false;
  out.command.t_ns = t_ns;
  const double dt = model_.dt_s;

  // Fresh state?
  if (!state_ || static_cast<double>(t_ns - state_->t_ns) * 1e-9 > options_.state_timeout_s) {
    mode_ = ControllerMode::kNoState;
    have_prev_ = false;  // the next error would span the gap
    last_u_.setZero();
    last_u_t_ns_ = t_ns;
    out.mode = mode_;
    out.wind = wind_.estimate();
    return out;  // level hover: the default command
  }
  const VehicleStateInput& s = *state_;
  const StateVector x = s.model_state();
  out.x = x;

  // 1. Wind: the error of the last step's prediction.
  if (have_prev_ && s.t_ns != prev_state_t_ns_) {
    const double gap = static_cast<double>(s.t_ns - prev_state_t_ns_) * 1e-9;
    if (std::abs(gap - dt) <= 0.25 * dt) wind_.update(s.t_ns, prev_x_, prev_u_, x);
  }
  out.wind = wind_.estimate();

  update_mode(t_ns, s);
  const InputVector u = command(s, x, dt, out);

  have_prev_ = true;
  prev_state_t_ns_ = s.t_ns;
  prev_x_ = x;
  prev_u_ = u;
  interval_u_integral_s_.setZero();
  segment_start_t_ns_ = t_ns;
  segment_u_ = u;
  return out;
}

ControlOutput Controller::revise(std::int64_t t_ns) {
  ControlOutput out;
  out.step_accepted = false;
  out.mode = mode_;
  out.command.t_ns = t_ns;
  out.wind = wind_.estimate();
  const double dt = model_.dt_s;
  const auto grid_end_t_ns = last_step_t_ns_ + static_cast<std::int64_t>(std::llround(dt * 1e9));
  const bool in_interval = have_step_ && have_prev_ && t_ns > last_u_t_ns_ && t_ns < grid_end_t_ns;
  const bool state_fresh =
      state_ && static_cast<double>(t_ns - state_->t_ns) * 1e-9 <= options_.state_timeout_s;
  if (!in_interval || !state_fresh || !trajectory_since_command_ || !trajectory_fresh_ ||
      mode_ == ControllerMode::kNoState)
    return out;
  out.step_accepted = true;
  trajectory_since_command_ = false;
  const VehicleStateInput& s = *state_;
  const StateVector x = s.model_state();
  out.x = x;

  update_mode(t_ns, s);
  const InputVector u = command(s, x, static_cast<double>(t_ns - last_u_t_ns_) * 1e-9, out);

  // The model's input over this grid interval: each command weighted by how long it is flown.
  interval_u_integral_s_ += segment_u_ * (static_cast<double>(t_ns - segment_start_t_ns_) * 1e-9);
  segment_start_t_ns_ = t_ns;
  segment_u_ = u;
  prev_u_ = (interval_u_integral_s_ + u * (static_cast<double>(grid_end_t_ns - t_ns) * 1e-9)) / dt;
  return out;
}

void Controller::update_mode(std::int64_t t_ns, const VehicleStateInput& s) {
  if (trajectory_fresh_ && static_cast<double>(t_ns - trajectory_->stamp_t_ns) * 1e-9 > options_.trajectory_timeout_s)
    trajectory_fresh_ = false;
  if (trajectory_fresh_) {
    mode_ = ControllerMode::kTracking;
  } else if (mode_ == ControllerMode::kTracking || mode_ == ControllerMode::kNoState) {
    mode_ = ControllerMode::kBraking;
    hold_yaw_rad_ = s.yaw_rad;
    brake_start_t_ns_ = t_ns;
  }
  if (mode_ == ControllerMode::kBraking &&
      (s.vel_w_mps.head<2>().norm() < options_.brake_done_speed_mps ||
       static_cast<double>(t_ns - brake_start_t_ns_) * 1e-9 >= options_.max_brake_s)) {
    mode_ = ControllerMode::kHolding;
    hold_pos_w_m_ = s.pos_w_m;
  }
}

InputVector Controller::command(const VehicleStateInput& s, const StateVector& x, double since_last_command_s,
                                ControlOutput& out) {
  const StateVector w = options_.wind_correction ? out.wind.applied_bias() : StateVector::Zero();

  // 2. Reference and the error the LQR sees.
  StateVector x_ref = x;
  StateVector e = StateVector::Zero();
  double z_ref = s.pos_w_m.z();
  if (mode_ == ControllerMode::kTracking) {
    const PursuitPoint pp = pure_pursuit(trajectory_->points, s.pos_w_m, options_.lookahead_m, pursuit_hint_);
    pursuit_hint_ = pp.segment;
    out.pursuit = pp;
    const Eigen::Vector2d d = (pp.carrot_w_m - s.pos_w_m).head<2>();
    const double dist = d.norm();
    const Eigen::Vector2d dir = dist > 1e-6 ? Eigen::Vector2d(d / dist) : pp.tangent_w;
    Eigen::Vector2d e_p, v_ref;
    if (pp.at_end) {
      e_p = -d;
      v_ref.setZero();
    } else {
      e_p = -std::max(0.0, dist - options_.lookahead_m) * dir;
      const double stoppable = std::sqrt(2.0 * options_.end_decel_mps2 * std::max(0.0, pp.remaining_m));
      v_ref = std::min(pp.speed_mps, stoppable) * dir;
    }
    x_ref << s.pos_w_m.x() - e_p.x(), s.pos_w_m.y() - e_p.y(), v_ref.x(), v_ref.y(), pp.yaw_rad;
    z_ref = pp.carrot_w_m.z();
  } else if (mode_ == ControllerMode::kBraking) {
    x_ref << s.pos_w_m.x(), s.pos_w_m.y(), 0.0, 0.0, hold_yaw_rad_;
  } else {  // kHolding
    x_ref << hold_pos_w_m_.x(), hold_pos_w_m_.y(), 0.0, 0.0, hold_yaw_rad_;
    z_ref = hold_pos_w_m_.z();
  }
  e = x - x_ref;
  e(kYaw) = wrap_angle_rad(e(kYaw));
  // Keep the reference yaw next to the vehicle's so the steady input sees no 2 pi jump.
  x_ref(kYaw) = x(kYaw) - e(kYaw);

  // 3-4. Steady input, LQR, limits; the tilt rate over the time since the last command (at most
  // one model step, as after a stall the limit would otherwise allow a jump).
  const InputVector u_ss = steady_input(x_ref, w);
  InputVector u = u_ss - lqr_.K * e;
  Eigen::Vector2d tilt = u.head<2>();
  bool sat = false;
  if (tilt.norm() > options_.max_tilt_rad) {
    tilt *= options_.max_tilt_rad / tilt.norm();
    sat = true;
  }
  const double max_step = options_.max_tilt_rate_radps * std::min(since_last_command_s, model_.dt_s);
  for (int i = 0; i < 2; ++i) {
    const double lo = last_u_(i) - max_step, hi = last_u_(i) + max_step;
    if (tilt(i) < lo || tilt(i) > hi) sat = true;
    tilt(i) = std::clamp(tilt(i), lo, hi);
  }
  double yaw_rate = u(kYawRate);
  if (std::abs(yaw_rate) > options_.max_yaw_rate_radps) {
    yaw_rate = std::copysign(options_.max_yaw_rate_radps, yaw_rate);
    sat = true;
  }
  u << tilt, yaw_rate;
  last_u_ = u;
  last_u_t_ns_ = out.command.t_ns;

  // 5. To the autopilot.
  const Eigen::Vector2d body = body_tilt_from_world(u(kRollW), u(kPitchW), s.yaw_rad);
  out.command.roll_rad = body(0);
  out.command.pitch_rad = body(1);
  out.command.yaw_mode = YawMode::kRate;
  out.command.yaw_rad = x_ref(kYaw);
  out.command.yaw_rate_radps = u(kYawRate);
  out.command.vertical_mode = VerticalMode::kClimbRate;
  out.command.climb_rate_mps =
      std::clamp(options_.climb_gain_per_s * (z_ref - s.pos_w_m.z()), -options_.max_climb_rate_mps, options_.max_climb_rate_mps);

  out.mode = mode_;
  out.u_world = u;
  out.u_steady = u_ss;
  out.x_ref = x_ref;
  out.error = e;
  out.saturated = sat;
  return u;
}

}  // namespace mav::controller
