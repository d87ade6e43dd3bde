#pragma once
// The learned linear model of the vehicle in the world frame (seed Eq. 7 and 9):
//
//     x(t+1) = A x(t) + B u(t) [+ w(t)],
//
// x = [x, y, vx, vy, yaw], u = [roll_w, pitch_w, yaw_rate] (types.hpp), one step = dt_s.
// It carries the distribution of its one-step prediction errors in calm air (mean and variance
// per state), which the wind estimator compares the windy errors with (seed Sec. V-C).
#include <string>

#include "mav_config/config.hpp"
#include "mav_controller/types.hpp"

namespace mav::controller {

/// One-step error statistics e = x(t+1) - (A x(t) + B u(t)) over calm-air data.
struct ErrorStatistics {
  StateVector mean = StateVector::Zero();
  StateVector variance = StateVector::Zero();
  long samples = 0;
};

struct LinearModel {
  StateMatrix A = StateMatrix::Identity();
  InputMatrix B = InputMatrix::Zero();
  double dt_s = 0.05;
  /// Calm-air one-step errors; samples = 0 when unknown (the wind estimator then refuses it).
  ErrorStatistics calm_error;

  /// Eq. 7 (w = 0) or Eq. 9.
  StateVector predict(const StateVector& x, const InputVector& u) const { return A * x + B * u; }
  StateVector predict(const StateVector& x, const InputVector& u, const StateVector& w) const {
    return A * x + B * u + w;
  }
  /// The one-step error of the observed next state; its yaw component wrapped into (-pi, pi].
  StateVector one_step_error(const StateVector& x, const InputVector& u, const StateVector& x_next) const;

  /// The model with A's x and y columns replaced by the unit vectors e_x, e_y: positions
  /// integrate, nothing else depends on where the vehicle is. The air and the airframe are the
  /// same everywhere, so a learned position coefficient can only be an artefact of the
  /// identification flight: the excitation's position feedback (tilt -= k_p p) acts a step late
  /// through the attitude loop, and a free fit explains that lag with p (in the simulator
  /// A(vx, x) = -0.35 B(vx, pitch_w) k_p for k_p = 0.01 / 0.02 / 0.04 rad/m, and 0 for k_p = 0).
  /// Within the few metres that flight covers it is invisible; 200 m away A(vx, x) = -0.0025
  /// (m/s per step per m) is a phantom 0.5 m/s-per-step deceleration that the steady input then
  /// holds against (the speed runaway of long flights, controller.hpp).
  LinearModel position_invariant() const;
  /// The largest |A(i, x) - [i == x]| and |A(i, y) - [i == y]|: 0 for a position-invariant model.
  double position_coupling() const;

  /// Throws config::ConfigError naming `source`, the key and what was expected: non-finite
  /// entries, dt_s outside (0, 10], negative or non-finite calm variances.
  void validate(const std::string& source = "controller::LinearModel") const;

  /// Reads the YAML written by save_yaml(): dt_s, A (25 numbers, row-major 5x5), B (15 numbers,
  /// row-major 5x3), optional calm_error {mean: [5], variance: [5], samples}. Wrong sizes,
  /// non-numbers, non-finite values and unknown keys are refused (ConfigError with file and key).
  static LinearModel from_config(const config::Node& node);
  static LinearModel load_yaml(const std::string& path);
  /// Writes the model as YAML with 17 significant digits (round-trips exactly); `comment` lines
  /// are written first as '# ...'. Throws std::runtime_error when the file cannot be written.
  void save_yaml(const std::string& path, const std::string& comment = "") const;
  std::string to_yaml(const std::string& comment = "") const;
};

}  // namespace mav::controller

namespace mav::controller {

/// A first-principles stand-in for a learned model (tests, benchmarks, a first flight before
/// sysid): a point mass tilted by the world-frame commands with linear drag, exact discretisation
/// of  p' = v,  v' = g [pitch_w, -roll_w] - drag v,  yaw' = yaw_rate  over dt (zero-order hold).
/// calm_sigma (per state) fills calm_error.variance (mean 0, samples 1000) when > 0.
LinearModel point_mass_model(double dt_s, double drag_per_s = 0.3, double gravity_mps2 = 9.81,
                             const StateVector& calm_sigma = StateVector::Zero());

}  // namespace mav::controller
