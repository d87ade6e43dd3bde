#include "mav_controller/linear_model.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "mav_files/atomic_file.hpp"

namespace mav::controller {

namespace {

std::string list_text(const double* v, int n) {
  std::ostringstream s;
  s << std::setprecision(17) << "[";
  for (int i = 0; i < n; ++i) s << (i ? ", " : "") << v[i];
  s << "]";
  return s.str();
}

template <typename M>
std::string row_major_text(const M& m) {
  Eigen::Matrix<double, M::RowsAtCompileTime, M::ColsAtCompileTime, Eigen::RowMajor> r = m;
  return list_text(r.data(), static_cast<int>(r.size()));
}

template <typename M>
M read_row_major(const config::Node& node, const std::string& key, int rows, int cols) {
  if (!node.has(key)) node.fail(key, "a list of " + std::to_string(rows * cols) + " numbers (row-major " +
                                         std::to_string(rows) + "x" + std::to_string(cols) + ")", "absent");
  const auto v = node.get_double_list(key, {}, static_cast<std::size_t>(rows * cols));
  M m;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const double d = v[static_cast<std::size_t>(r * cols + c)];
      if (!std::isfinite(d)) node.fail(key + "[" + std::to_string(r * cols + c) + "]", "a finite number", "inf");
      m(r, c) = d;
    }
  return m;
}

StateVector read_vector(const config::Node& node, const std::string& key) {
  const auto v = node.get_double_list(key, {}, kStateDim);
  if (v.size() != kStateDim) node.fail(key, "a list of 5 numbers", "absent");
  StateVector out;
  for (int i = 0; i < kStateDim; ++i) {
    if (!std::isfinite(v[static_cast<std::size_t>(i)])) node.fail(key, "finite numbers", "inf");
    out(i) = v[static_cast<std::size_t>(i)];
  }
  return out;
}

}  // namespace

StateVector LinearModel::one_step_error(const StateVector& x, const InputVector& u, const StateVector& x_next) const {
  StateVector e = x_next - predict(x, u);
  e(kYaw) = wrap_angle_rad(e(kYaw));
  return e;
}

LinearModel LinearModel::position_invariant() const {
  LinearModel m = *this;
  m.A.col(kX) = StateVector::Unit(kX);
  m.A.col(kY) = StateVector::Unit(kY);
  return m;
}

double LinearModel::position_coupling() const {
  return std::max((A.col(kX) - StateVector::Unit(kX)).cwiseAbs().maxCoeff(),
                  (A.col(kY) - StateVector::Unit(kY)).cwiseAbs().maxCoeff());
}

void LinearModel::validate(const std::string& source) const {
  if (!A.allFinite()) throw config::ConfigError(source, "A", "finite entries");
  if (!B.allFinite()) throw config::ConfigError(source, "B", "finite entries");
  if (!(dt_s > 0.0 && dt_s <= 10.0)) throw config::ConfigError(source, "dt_s", "a number in (0, 10]");
  if (!calm_error.mean.allFinite()) throw config::ConfigError(source, "calm_error.mean", "finite entries");
  if (!calm_error.variance.allFinite() || (calm_error.variance.array() < 0.0).any())
    throw config::ConfigError(source, "calm_error.variance", "finite entries >= 0");
  if (calm_error.samples < 0) throw config::ConfigError(source, "calm_error.samples", "an integer >= 0");
}

LinearModel LinearModel::from_config(const config::Node& node) {
  if (!node.is_map()) node.fail("", "a mapping with dt_s, A, B");
  node.reject_unknown_keys({"dt_s", "A", "B", "calm_error", "state", "input"});
  LinearModel m;
  if (!node.has("dt_s")) node.fail("dt_s", "a number in (0, 10]", "absent");
  m.dt_s = node.get_double("dt_s", m.dt_s, {1e-6, 10.0});
  m.A = read_row_major<StateMatrix>(node, "A", kStateDim, kStateDim);
  m.B = read_row_major<InputMatrix>(node, "B", kStateDim, kInputDim);
  if (node.has("calm_error")) {
    const config::Node c = node.child("calm_error");
    c.reject_unknown_keys({"mean", "variance", "samples"});
    m.calm_error.mean = read_vector(c, "mean");
    m.calm_error.variance = read_vector(c, "variance");
    if ((m.calm_error.variance.array() < 0.0).any()) c.fail("variance", "numbers >= 0");
    m.calm_error.samples = c.get_int("samples", 0, {1.0, 1e12});
  }
  m.validate(node.file());
  return m;
}

LinearModel LinearModel::load_yaml(const std::string& path) { return from_config(config::Node::load_file(path)); }

std::string LinearModel::to_yaml(const std::string& comment) const {
  std::ostringstream s;
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) s << "# " << line << "\n";
  s << "# Learned world-frame model x(t+1) = A x(t) + B u(t) (seed Eq. 7); matrices row-major.\n";
  s << "state: [x_m, y_m, vx_mps, vy_mps, yaw_rad]\n";
  s << "input: [roll_w_rad, pitch_w_rad, yaw_rate_radps]\n";
  s << std::setprecision(17) << "dt_s: " << dt_s << "\n";
  s << "A: " << row_major_text(A) << "\n";
  s << "B: " << row_major_text(B) << "\n";
  if (calm_error.samples > 0) {
    s << "calm_error:\n";
    s << "  mean: " << list_text(calm_error.mean.data(), kStateDim) << "\n";
    s << "  variance: " << list_text(calm_error.variance.data(), kStateDim) << "\n";
    s << "  samples: " << calm_error.samples << "\n";
  }
  return s.str();
}

void LinearModel::save_yaml(const std::string& path, const std::string& comment) const {
  try {
    files::write_file_atomically(path, to_yaml(comment));  // a flight never loads half a model
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("controller::LinearModel: cannot write ") + e.what());
  }
}

}  // namespace mav::controller

namespace mav::controller {

LinearModel point_mass_model(double dt_s, double drag_per_s, double gravity_mps2, const StateVector& calm_sigma) {
  LinearModel m;
  m.dt_s = dt_s;
  // Exact ZOH of v' = -c v + a: v+ = e v + (1 - e)/c a, p+ = p + (1 - e)/c v + (dt - (1 - e)/c)/c a.
  const double c = drag_per_s;
  const double e = std::exp(-c * dt_s);
  const double f = c > 0.0 ? (1.0 - e) / c : dt_s;                         // int_0^dt e^{-c s} ds
  const double h = c > 0.0 ? (dt_s - f) / c : 0.5 * dt_s * dt_s;           // int_0^dt f(s) ds
  m.A = StateMatrix::Identity();
  m.A(kX, kVx) = f;
  m.A(kY, kVy) = f;
  m.A(kVx, kVx) = e;
  m.A(kVy, kVy) = e;
  m.B = InputMatrix::Zero();
  m.B(kX, kPitchW) = gravity_mps2 * h;
  m.B(kY, kRollW) = -gravity_mps2 * h;
  m.B(kVx, kPitchW) = gravity_mps2 * f;
  m.B(kVy, kRollW) = -gravity_mps2 * f;
  m.B(kYaw, kYawRate) = dt_s;
  if ((calm_sigma.array() > 0.0).any()) {
    m.calm_error.variance = calm_sigma.cwiseAbs2();
    m.calm_error.samples = 1000;
  }
  return m;
}

}  // namespace mav::controller
