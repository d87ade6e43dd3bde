#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "mav_controller_eval/sim_loop.hpp"
#include "mav_files/atomic_file.hpp"

namespace mav::controller::eval {

WindEvalResult wind_evaluation(const LinearModel& learned, const CourseResult& flight) {
  // Scored with the model the controller flew (its position-invariant form, controller.hpp).
  const LinearModel model = learned.position_invariant();
  if (model.calm_error.samples <= 0)
    throw std::invalid_argument("controller::eval::wind_evaluation: the model has no calm-air error statistics");
  WindEvalResult r;
  const auto& s = flight.steps;
  const std::int64_t dt_ns = static_cast<std::int64_t>(std::llround(model.dt_s * 1e9));
  StateVector weight = StateVector::Zero();
  for (int i = 0; i < 4; ++i) weight(i) = 1.0 / std::sqrt(model.calm_error.variance(i));
  long better = 0, applied = 0;
  StateVector better_i = StateVector::Zero();
  for (std::size_t k = 0; k + 1 < s.size(); ++k) {
    if (s[k].mode == ControllerMode::kNoState || s[k + 1].t_ns - s[k].t_ns != dt_ns) continue;
    WindEvalRow row;
    row.t_ns = s[k].t_ns;
    row.error_original = model.one_step_error(s[k].x, s[k].u, s[k + 1].x);
    row.bias = s[k].wind.bias;
    row.applied = s[k].wind.applied;
    row.error_corrected = row.error_original - s[k].wind.applied_bias();
    row.wind_true_world_mps = s[k].wind_true_world_mps;
    const double no = row.error_original.cwiseProduct(weight).norm();
    const double nc = row.error_corrected.cwiseProduct(weight).norm();
    if (nc < no) ++better;
    if (row.applied) ++applied;
    for (int i = 0; i < kStateDim; ++i)
      if (std::abs(row.error_corrected(i)) < std::abs(row.error_original(i))) better_i(i) += 1.0;
    r.rows.push_back(row);
  }
  const double n = static_cast<double>(r.rows.size());
  if (r.rows.empty()) return r;
  for (const auto& row : r.rows) {
    r.mean_error_original += row.error_original / n;
    r.mean_error_corrected += row.error_corrected / n;
    r.rms_error_original += row.error_original.cwiseAbs2() / n;
    r.rms_error_corrected += row.error_corrected.cwiseAbs2() / n;
  }
  r.rms_error_original = r.rms_error_original.cwiseSqrt();
  r.rms_error_corrected = r.rms_error_corrected.cwiseSqrt();
  r.fraction_better = static_cast<double>(better) / n;
  r.fraction_applied = static_cast<double>(applied) / n;
  r.fraction_better_per_state = better_i / n;
  return r;
}

void write_wind_eval_csv(const std::string& path, const WindEvalResult& r) {
  std::ostringstream f;
  f << "t_s";
  for (const char* p : {"err_orig_", "err_corr_", "bias_"})
    for (int i = 0; i < kStateDim; ++i) f << "," << p << state_name(i);
  f << ",applied,wind_x_mps,wind_y_mps,wind_z_mps\n" << std::setprecision(9);
  for (const auto& row : r.rows) {
    f << 1e-9 * static_cast<double>(row.t_ns);
    for (int i = 0; i < kStateDim; ++i) f << "," << row.error_original(i);
    for (int i = 0; i < kStateDim; ++i) f << "," << row.error_corrected(i);
    for (int i = 0; i < kStateDim; ++i) f << "," << row.bias(i);
    f << "," << (row.applied ? 1 : 0);
    for (int i = 0; i < 3; ++i) f << "," << row.wind_true_world_mps(i);
    f << "\n";
  }
  try {
    files::write_file_atomically(path, f.str());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("controller::eval: cannot write ") + e.what());
  }
}

}  // namespace mav::controller::eval
