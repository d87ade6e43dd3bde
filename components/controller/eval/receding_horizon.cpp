#include "mav_controller_eval/receding_horizon.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mav_controller/pure_pursuit.hpp"
#include "mav_controller_eval/sim_loop.hpp"
#include "mav_sim/simulation.hpp"

namespace mav::controller::eval {

namespace {

/// Arc length at each point of a polyline (horizontal).
std::vector<double> arc_lengths(const std::vector<TrajectoryPoint>& pts) {
  std::vector<double> s(pts.size(), 0.0);
  for (std::size_t i = 1; i < pts.size(); ++i) s[i] = s[i - 1] + (pts[i].pos_w_m - pts[i - 1].pos_w_m).head<2>().norm();
  return s;
}

/// Position and heading on the polyline at arc length s (clamped to its ends).
void at_arc(const std::vector<TrajectoryPoint>& pts, const std::vector<double>& arc, double s, Eigen::Vector3d& p,
            double& yaw) {
  const std::size_t n = pts.size();
  s = std::clamp(s, 0.0, arc.back());
  std::size_t i = static_cast<std::size_t>(std::upper_bound(arc.begin(), arc.end(), s) - arc.begin());
  i = std::clamp<std::size_t>(i, 1, n - 1);
  const double len = arc[i] - arc[i - 1];
  const double f = len > 0.0 ? (s - arc[i - 1]) / len : 0.0;
  p = pts[i - 1].pos_w_m + f * (pts[i].pos_w_m - pts[i - 1].pos_w_m);
  const Eigen::Vector2d d = (pts[i].pos_w_m - pts[i - 1].pos_w_m).head<2>();
  yaw = std::atan2(d.y(), d.x());
}

}  // namespace

Trajectory make_guide_path(double length_m, double straight_m, double turn_leg_m, double turn_rad, double speed_mps,
                           double height_m) {
  if (!(length_m > 0.0) || !(straight_m > 0.0) || !(turn_leg_m >= 0.0) || !(speed_mps > 0.0))
    throw std::invalid_argument("controller::eval::make_guide_path: lengths and speed must be positive");
  constexpr double kStep = 0.5;
  Trajectory t;
  Eigen::Vector3d p(0.0, 0.0, height_m);
  double s = 0.0;
  int leg = 0;
  double leg_left = straight_m;
  double heading = 0.0;
  auto push = [&](double yaw) {
    TrajectoryPoint q;
    q.t_from_start_s = s / speed_mps;
    q.pos_w_m = p;
    q.yaw_rad = yaw;
    q.vel_w_mps = speed_mps * Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0);
    t.points.push_back(q);
  };
  push(heading);
  while (s < length_m) {
    if (leg_left <= 1e-9) {
      ++leg;
      // Legs: straight, +turn, straight, -turn, ...
      if (leg % 2 == 0) {
        heading = 0.0;
        leg_left = straight_m;
      } else {
        heading = ((leg / 2) % 2 == 0) ? turn_rad : -turn_rad;
        leg_left = turn_leg_m;
      }
      if (leg_left <= 1e-9) continue;
    }
    const double step = std::min(kStep, leg_left);
    p += step * Eigen::Vector3d(std::cos(heading), std::sin(heading), 0.0);
    s += step;
    leg_left -= step;
    push(heading);
  }
  return t;
}

sim::WindOptions deploy_wind(std::uint64_t seed) {
  sim::WindOptions w;
  w.seed = seed;
  w.mean_world_mps = Eigen::Vector3d(0.5, 0.3, 0.0);
  w.gusts.enabled = true;
  w.gusts.rate_per_s = 0.1;
  w.gusts.amplitude_min_mps = 1.0;
  w.gusts.amplitude_max_mps = 3.0;
  return w;
}

RecedingHorizonResult fly_receding_horizon(const LinearModel& model, const ControllerOptions& copt,
                                           const Trajectory& guide, const RecedingHorizonOptions& o, double settle_s) {
  if (guide.points.size() < 2) throw std::invalid_argument("controller::eval::fly_receding_horizon: guide needs 2+ points");
  if (!(o.horizon_m > 0.0) || !(o.point_spacing_m > 0.0) || !(o.speed_mps > 0.0) || !(o.replan_period_s > 0.0) ||
      !(o.duration_s > 0.0))
    throw std::invalid_argument("controller::eval::fly_receding_horizon: horizon, spacing, speed, period and duration must be positive");
  sim::SimulationOptions so;
  so.wind = o.wind;
  so.start_height_agl_m = guide.points.front().pos_w_m.z();
  so.start_yaw_rad = guide.points.front().yaw_rad;
  sim::Simulation sim(so, empty_forest());
  const int per_step = static_cast<int>(std::lround(so.truth_rate_hz / o.control_rate_hz));
  if (per_step < 1 || std::abs(per_step * o.control_rate_hz - so.truth_rate_hz) > 1e-9)
    throw std::invalid_argument("controller::eval::fly_receding_horizon: control rate must divide the truth rate");
  if (std::abs(1.0 / o.control_rate_hz - model.dt_s) > 1e-9)
    throw std::invalid_argument("controller::eval::fly_receding_horizon: the model's dt_s must be the control period");
  Controller controller(model, copt);
  const std::vector<double> arc = arc_lengths(guide.points);
  const int steps = static_cast<int>(std::lround(o.duration_s * o.control_rate_hz));
  const int replan = std::max(1, static_cast<int>(std::lround(o.replan_period_s * o.control_rate_hz)));
  const int n_points = std::max(1, static_cast<int>(std::lround(o.horizon_m / o.point_spacing_m)));
  RecedingHorizonResult r;
  std::size_t hint = 0;
  double s_vehicle = 0.0;
  sim::TruthSample truth = sim.truth();
  for (int k = 0; k < steps; ++k) {
    const VehicleStateInput s = state_from_truth(truth);
    controller.on_state(s);
    const PursuitPoint proj = pure_pursuit(guide.points, s.pos_w_m, 0.0, hint);
    hint = proj.segment;
    s_vehicle = proj.arc_projection_m;
    if (s_vehicle + o.horizon_m > arc.back()) break;  // the guide ends: the flight is over
    if (k % replan == 0) {
      // A fresh trajectory from the vehicle, like the planner's (its point 0 is the vehicle).
      Trajectory t;
      t.stamp_t_ns = s.t_ns;
      t.start_t_ns = s.t_ns;
      Eigen::Vector3d p;
      double yaw = 0.0;
      at_arc(guide.points, arc, s_vehicle, p, yaw);
      TrajectoryPoint q0;
      q0.pos_w_m = Eigen::Vector3d(s.pos_w_m.x(), s.pos_w_m.y(), p.z());
      q0.yaw_rad = yaw;
      q0.vel_w_mps = o.speed_mps * Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0);
      t.points.push_back(q0);
      for (int i = 1; i <= n_points; ++i) {
        TrajectoryPoint q;
        at_arc(guide.points, arc, s_vehicle + i * o.point_spacing_m, q.pos_w_m, q.yaw_rad);
        q.t_from_start_s = t.points.back().t_from_start_s +
                           std::max(1e-3, (q.pos_w_m - t.points.back().pos_w_m).head<2>().norm()) / o.speed_mps;
        q.vel_w_mps = o.speed_mps * Eigen::Vector3d(std::cos(q.yaw_rad), std::sin(q.yaw_rad), 0.0);
        t.points.push_back(q);
      }
      controller.on_trajectory(t);
    }
    const ControlOutput out = controller.step(s.t_ns);
    RecedingHorizonStep st;
    st.t_ns = s.t_ns;
    st.x = s.model_state();
    st.x_ref = out.x_ref;
    st.u = out.u_world;
    st.u_steady = out.u_steady;
    st.wind = out.wind;
    st.speed_mps = s.vel_w_mps.head<2>().norm();
    st.ref_speed_mps = out.x_ref.segment<2>(kVx).norm();
    st.cross_track_m = proj.cross_track_m;
    st.saturated = out.saturated;
    st.mode = out.mode;
    st.wind_true_world_mps = truth.wind_world_mps;
    r.steps.push_back(st);
    sim.submit_command(to_setpoint(out.command));
    for (int i = 0; i < per_step; ++i) truth = sim.advance();
  }
  r.distance_m = s_vehicle;
  r.rejected_trajectories = controller.rejected_trajectories();
  r.contacts = sim.contact_count();
  long n = 0, full = 0, applied = 0, sat = 0;
  double sum_v = 0.0, sum_e2 = 0.0;
  const std::int64_t t0 = r.steps.empty() ? 0 : r.steps.front().t_ns;
  for (const auto& st : r.steps) {
    if (st.wind.window_size >= static_cast<std::uint32_t>(copt.wind.window_size)) {
      ++full;
      if (st.wind.applied) ++applied;
    }
    if (1e-9 * static_cast<double>(st.t_ns - t0) < settle_s || st.mode != ControllerMode::kTracking) continue;
    ++n;
    if (st.saturated) ++sat;
    sum_v += st.speed_mps;
    sum_e2 += (st.speed_mps - st.ref_speed_mps) * (st.speed_mps - st.ref_speed_mps);
    r.max_speed_mps = std::max(r.max_speed_mps, st.speed_mps);
  }
  if (n > 0) {
    r.mean_speed_mps = sum_v / static_cast<double>(n);
    r.rms_speed_error_mps = std::sqrt(sum_e2 / static_cast<double>(n));
    r.fraction_saturated = static_cast<double>(sat) / static_cast<double>(n);
  }
  if (full > 0) r.fraction_applied = static_cast<double>(applied) / static_cast<double>(full);
  return r;
}

}  // namespace mav::controller::eval
