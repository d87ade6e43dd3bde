#include "mav_controller/sysid.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <numbers>
#include <sstream>

#include <Eigen/QR>

namespace mav::controller {

namespace {

constexpr const char* kOptionsName = "controller::SysIdOptions";
/// Regressors of the fit: the velocities, yaw and the inputs (not the positions).
constexpr int kFreeRegressors = 6;

/// Gap-free runs of the log with yaw unwrapped along each run.
struct Runs {
  std::vector<std::vector<FlightSample>> runs;
  double dt_s = 0.0;
  long gaps = 0;
};

Runs split_runs(const std::vector<FlightSample>& samples, const SysIdOptions& o) {
  if (samples.size() < 2) throw SysIdError("sysid: need at least 2 samples, got " + std::to_string(samples.size()));
  std::vector<double> diffs;
  diffs.reserve(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto& s = samples[i];
    if (!s.x.allFinite() || !s.u.allFinite())
      throw SysIdError("sysid: sample " + std::to_string(i) + " (t_ns " + std::to_string(s.t_ns) + ") is not finite");
    if (i > 0) {
      if (s.t_ns <= samples[i - 1].t_ns)
        throw SysIdError("sysid: stamps must strictly increase (sample " + std::to_string(i) + ")");
      diffs.push_back(1e-9 * static_cast<double>(s.t_ns - samples[i - 1].t_ns));
    }
  }
  Runs r;
  if (o.dt_s > 0.0) {
    r.dt_s = o.dt_s;
  } else {
    std::vector<double> d = diffs;
    std::nth_element(d.begin(), d.begin() + static_cast<long>(d.size() / 2), d.end());
    r.dt_s = d[d.size() / 2];
  }
  r.runs.push_back({samples[0]});
  for (std::size_t i = 1; i < samples.size(); ++i) {
    const bool step = std::abs(diffs[i - 1] - r.dt_s) <= o.step_tolerance * r.dt_s;
    if (!step) {
      ++r.gaps;
      r.runs.push_back({});
    }
    FlightSample s = samples[i];
    if (!r.runs.back().empty()) {
      const double prev = r.runs.back().back().x(kYaw);
      s.x(kYaw) = prev + wrap_angle_rad(s.x(kYaw) - prev);
    }
    r.runs.back().push_back(s);
  }
  return r;
}

struct Pairs {
  Eigen::MatrixXd Z;  ///< N x 8: [x(t)^T u(t)^T]
  Eigen::MatrixXd Y;  ///< N x 5: x(t+1)^T
};

Pairs make_pairs(const std::vector<std::vector<FlightSample>>& runs) {
  long n = 0;
  for (const auto& r : runs) n += std::max<long>(0, static_cast<long>(r.size()) - 1);
  Pairs p{Eigen::MatrixXd(n, kStateDim + kInputDim), Eigen::MatrixXd(n, kStateDim)};
  long k = 0;
  for (const auto& r : runs)
    for (std::size_t i = 0; i + 1 < r.size(); ++i, ++k) {
      p.Z.row(k).head<kStateDim>() = r[i].x.transpose();
      p.Z.row(k).tail<kInputDim>() = r[i].u.transpose();
      p.Y.row(k) = r[i + 1].x.transpose();
    }
  return p;
}

/// Splits the runs at the pair index where the hold-out begins.
void split_holdout(const std::vector<std::vector<FlightSample>>& runs, long fit_pairs,
                   std::vector<std::vector<FlightSample>>& fit, std::vector<std::vector<FlightSample>>& hold) {
  long left = fit_pairs;
  for (const auto& r : runs) {
    const long pairs = std::max<long>(0, static_cast<long>(r.size()) - 1);
    if (left >= pairs) {
      fit.push_back(r);
      left -= pairs;
    } else if (left > 0) {
      fit.emplace_back(r.begin(), r.begin() + left + 1);
      hold.emplace_back(r.begin() + left, r.end());
      left = 0;
    } else {
      hold.push_back(r);
    }
  }
}

StateVector column_std(const Eigen::MatrixXd& m) {
  StateVector s;
  for (int i = 0; i < kStateDim; ++i) {
    const double mean = m.col(i).mean();
    s(i) = std::sqrt((m.col(i).array() - mean).square().mean());
  }
  return s;
}

FitScore score_runs(const LinearModel& model, const std::vector<std::vector<FlightSample>>& runs, int horizon) {
  FitScore f;
  const Pairs p = make_pairs(runs);
  f.pairs = p.Z.rows();
  if (f.pairs == 0) return f;
  Eigen::MatrixXd E(p.Z.rows(), kStateDim), D(p.Z.rows(), kStateDim);
  for (long k = 0; k < p.Z.rows(); ++k) {
    const StateVector x = p.Z.row(k).head<kStateDim>().transpose();
    const InputVector u = p.Z.row(k).tail<kInputDim>().transpose();
    E.row(k) = (p.Y.row(k).transpose() - model.predict(x, u)).transpose();
    D.row(k) = p.Y.row(k) - p.Z.row(k).head<kStateDim>();
  }
  const StateVector d_std = column_std(D);
  for (int i = 0; i < kStateDim; ++i) {
    const double rms = std::sqrt(E.col(i).array().square().mean());
    f.one_step_nrmse(i) = d_std(i) > 0.0 ? rms / d_std(i) : (rms > 0.0 ? INFINITY : 0.0);
    f.one_step_r2(i) = 1.0 - f.one_step_nrmse(i) * f.one_step_nrmse(i);
  }
  // Multi-step: open loop from the measured state, restarted every `horizon` steps.
  std::vector<StateVector> err, truth;
  for (const auto& r : runs) {
    StateVector xh = StateVector::Zero();
    for (std::size_t i = 0; i < r.size(); ++i) {
      if (i % static_cast<std::size_t>(horizon) == 0) {
        xh = r[i].x;
      } else {
        err.push_back(r[i].x - xh);
        truth.push_back(r[i].x);
      }
      xh = model.predict(xh, r[i].u);
    }
  }
  if (!err.empty()) {
    Eigen::MatrixXd Em(static_cast<long>(err.size()), kStateDim), Tm(static_cast<long>(err.size()), kStateDim);
    for (std::size_t k = 0; k < err.size(); ++k) {
      Em.row(static_cast<long>(k)) = err[k].transpose();
      Tm.row(static_cast<long>(k)) = truth[k].transpose();
    }
    const StateVector t_std = column_std(Tm);
    for (int i = 0; i < kStateDim; ++i) {
      const double rms = std::sqrt(Em.col(i).array().square().mean());
      f.multi_step_nrmse(i) = t_std(i) > 0.0 ? rms / t_std(i) : (rms > 0.0 ? INFINITY : 0.0);
    }
  }
  return f;
}

}  // namespace

void SysIdOptions::validate() const {
  auto bad = [](const char* key, const std::string& expected, double got) {
    std::ostringstream s;
    s << got;
    throw config::ConfigError(kOptionsName, key, expected, s.str());
  };
  if (!(dt_s >= 0.0 && dt_s <= 10.0)) bad("dt_s", "a number in [0, 10] (0: the median step)", dt_s);
  if (!(step_tolerance > 0.0 && step_tolerance <= 0.5)) bad("step_tolerance", "a number in (0, 0.5]", step_tolerance);
  if (!(holdout_fraction >= 0.0 && holdout_fraction <= 0.9)) bad("holdout_fraction", "a number in [0, 0.9]", holdout_fraction);
  if (horizon_steps < 2 || horizon_steps > 100000) bad("horizon_steps", "an integer in [2, 100000]", horizon_steps);
  if (min_pairs < kStateDim + kInputDim || min_pairs > 100000000) bad("min_pairs", "an integer in [8, 1e8]", min_pairs);
}

SysIdOptions SysIdOptions::from_config(const config::Node& node) {
  SysIdOptions o;
  if (node.is_null()) return o;
  node.reject_unknown_keys({"dt_s", "step_tolerance", "holdout_fraction", "horizon_steps", "min_pairs"});
  o.dt_s = node.get_double("dt_s", o.dt_s, {0.0, 10.0});
  o.step_tolerance = node.get_double("step_tolerance", o.step_tolerance, {1e-6, 0.5});
  o.holdout_fraction = node.get_double("holdout_fraction", o.holdout_fraction, {0.0, 0.9});
  o.horizon_steps = static_cast<int>(node.get_int("horizon_steps", o.horizon_steps, {2, 100000}));
  o.min_pairs = static_cast<int>(node.get_int("min_pairs", o.min_pairs, {8, 1e8}));
  o.validate();
  return o;
}

SysIdResult identify(const std::vector<FlightSample>& samples, const SysIdOptions& options) {
  options.validate();
  const Runs runs = split_runs(samples, options);
  long total = 0;
  for (const auto& r : runs.runs) total += std::max<long>(0, static_cast<long>(r.size()) - 1);
  const long hold_pairs = static_cast<long>(std::floor(options.holdout_fraction * static_cast<double>(total)));
  const long fit_pairs = total - hold_pairs;
  if (fit_pairs < options.min_pairs)
    throw SysIdError("sysid: " + std::to_string(fit_pairs) + " one-step pairs to fit (after " +
                     std::to_string(runs.gaps) + " gaps and the hold-out), need at least " +
                     std::to_string(options.min_pairs));
  std::vector<std::vector<FlightSample>> fit, hold;
  split_holdout(runs.runs, fit_pairs, fit, hold);
  const Pairs p = make_pairs(fit);

  // Column scaling so that the rank decision does not depend on units (m vs rad).
  Eigen::VectorXd scale = p.Z.colwise().norm().transpose();
  for (long j = 0; j < scale.size(); ++j) {
    if (scale(j) == 0.0) scale(j) = 1.0;
  }
  const Eigen::MatrixXd Zs = p.Z * scale.cwiseInverse().asDiagonal();
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Zs);
  qr.setThreshold(1e-10);
  SysIdResult res;
  res.rank = static_cast<int>(qr.rank());
  if (res.rank < kStateDim + kInputDim) {
    // Name the regressors the pivoting put last: those are the ones not excited independently.
    std::string which;
    for (int k = res.rank; k < kStateDim + kInputDim; ++k) {
      const int j = qr.colsPermutation().indices()(k);
      which += std::string(which.empty() ? "" : ", ") + (j < kStateDim ? state_name(j) : input_name(j - kStateDim));
    }
    throw SysIdError("sysid: the data does not excite every state and input (regressor rank " +
                     std::to_string(res.rank) + " of 8; dependent: " + which + ")");
  }
  // The fit itself: positions are not regressors (A's x, y columns are e_x, e_y, see
  // LinearModel::position_invariant): the position rows learn the increment p(t+1) - p(t), every
  // row learns it from [vx, vy, yaw, u].
  const std::array<int, kFreeRegressors> free = {kVx, kVy, kYaw, kStateDim + kRollW, kStateDim + kPitchW,
                                                 kStateDim + kYawRate};
  Eigen::MatrixXd Zf(p.Z.rows(), kFreeRegressors);
  for (int j = 0; j < kFreeRegressors; ++j) Zf.col(j) = Zs.col(free[static_cast<std::size_t>(j)]);
  Eigen::MatrixXd Yf = p.Y;
  Yf.col(kX) -= p.Z.col(kX);
  Yf.col(kY) -= p.Z.col(kY);
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qrf(Zf);
  const Eigen::MatrixXd theta_f = qrf.solve(Yf);  // 6 x 5, scaled
  Eigen::MatrixXd theta = Eigen::MatrixXd::Zero(kStateDim + kInputDim, kStateDim);  // 8 x 5: [A, B]^T
  theta(kX, kX) = 1.0;
  theta(kY, kY) = 1.0;
  for (int j = 0; j < kFreeRegressors; ++j) {
    const int r = free[static_cast<std::size_t>(j)];
    theta.row(r) = theta_f.row(j) / scale(r);
  }
  res.model.A = theta.topRows(kStateDim).transpose();
  res.model.B = theta.bottomRows(kInputDim).transpose();
  res.model.dt_s = runs.dt_s;
  res.fit_pairs = fit_pairs;
  res.gaps = runs.gaps;

  const Eigen::MatrixXd E = p.Y - p.Z * theta;
  for (int i = 0; i < kStateDim; ++i) {
    res.residual_rms(i) = std::sqrt(E.col(i).array().square().mean());
    res.model.calm_error.mean(i) = E.col(i).mean();
    res.model.calm_error.variance(i) = (E.col(i).array() - E.col(i).mean()).square().mean();
  }
  res.model.calm_error.samples = fit_pairs;
  res.model.validate("sysid");
  res.holdout = score_runs(res.model, hold, options.horizon_steps);
  return res;
}

FitScore score_model(const LinearModel& model, const std::vector<FlightSample>& samples, const SysIdOptions& options) {
  options.validate();
  SysIdOptions o = options;
  if (o.dt_s == 0.0) o.dt_s = model.dt_s;
  const Runs runs = split_runs(samples, o);
  return score_runs(model, runs.runs, options.horizon_steps);
}

std::string describe(const SysIdResult& r) {
  std::ostringstream s;
  s << std::setprecision(4);
  s << "fit pairs " << r.fit_pairs << ", hold-out pairs " << r.holdout.pairs << ", gaps " << r.gaps
    << ", dt " << r.model.dt_s << " s, rank " << r.rank << "\n";
  s << "state            residual_rms  calm_std  holdout_1step_nrmse  holdout_1step_r2  holdout_" << "multistep_nrmse\n";
  for (int i = 0; i < kStateDim; ++i) {
    s << std::left << std::setw(16) << state_name(i) << " " << std::setw(13) << r.residual_rms(i) << " "
      << std::setw(9) << std::sqrt(r.model.calm_error.variance(i)) << " " << std::setw(20) << r.holdout.one_step_nrmse(i)
      << " " << std::setw(17) << r.holdout.one_step_r2(i) << " " << r.holdout.multi_step_nrmse(i) << "\n";
  }
  return s.str();
}

}  // namespace mav::controller
