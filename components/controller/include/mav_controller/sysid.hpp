#pragma once
// System identification of the world-frame linear model (seed Eq. 7-8): the logged states and
// commands are stacked into the overdetermined system
//
//     X(t+1) = [A, B] [x(t); u(t)],      i.e.  Y = Theta Z,  Theta = [A, B] (5 x 8),
//
// solved in the least-squares sense (column-pivoting QR of Z^T, so a rank-deficient Z, i.e. data
// that does not excite every state and input, is detected and refused rather than fitted).
//
// A's position columns are not fitted: they are e_x, e_y (positions integrate, the dynamics do
// not depend on where the vehicle is; LinearModel::position_invariant), so every row is fitted
// on [vx, vy, yaw, u] and the position rows on the increment p(t+1) - p(t). A free fit learns
// A(vx, x) ~ -0.35 B(vx, pitch_w) k_p from an excitation with position feedback k_p (the
// feedback's part of the command acts a step late through the attitude loop), a term that is
// invisible in the few metres the flight covers and a phantom force 100 m away.
//
// The log must have a fixed step: consecutive stamps that differ from dt by more than
// step_tolerance are a gap and the pair across it is not used (the fit never spans a gap). Yaw is
// unwrapped along each gap-free run so the yaw row stays linear across +-pi.
//
// The last holdout_fraction of the pairs are held out of the fit and scored:
//   one-step NRMSE_i = RMS(e_i) / std(x_i(t+1) - x_i(t))  (the increment the model must explain;
//                       normalising by the state's own spread would make positions look perfect),
//   one-step R^2_i   = 1 - NRMSE_i^2 (same normalisation),
//   multi-step NRMSE_i: the model run open loop from the measured state for horizon_steps steps
//                       (restarted every horizon), RMS error over std(x_i) on the hold-out.
// The calm-air one-step error statistics stored in the model come from the fit's residuals.
#include <string>
#include <vector>

#include "mav_config/config.hpp"
#include "mav_controller/flight_log.hpp"
#include "mav_controller/linear_model.hpp"

namespace mav::controller {

struct SysIdOptions {
  /// The fixed step, s; 0 takes the median of the stamp differences.
  double dt_s = 0.0;
  /// A stamp difference outside dt (1 +- step_tolerance) is a gap.
  double step_tolerance = 0.05;
  /// Fraction of the pairs (the last ones) held out for scoring, [0, 0.9].
  double holdout_fraction = 0.2;
  /// Open-loop horizon of the multi-step score, steps.
  int horizon_steps = 20;
  /// The smallest number of fit pairs (at least a few times the 8 unknowns per row).
  int min_pairs = 40;

  void validate() const;
  static SysIdOptions from_config(const config::Node& node);
};

struct FitScore {
  StateVector one_step_nrmse = StateVector::Zero();
  StateVector one_step_r2 = StateVector::Zero();
  StateVector multi_step_nrmse = StateVector::Zero();
  long pairs = 0;
};

struct SysIdResult {
  LinearModel model;            ///< A, B, dt_s and the calm error statistics of the fit pairs
  StateVector residual_rms = StateVector::Zero();  ///< of the fit pairs
  FitScore holdout;             ///< pairs = 0 when holdout_fraction = 0
  long fit_pairs = 0;
  long gaps = 0;                ///< stamp differences that were not one step
  int rank = 0;                 ///< of the regressor matrix [x; u] (8 when every state and input is excited)
};

/// Thrown for data that cannot give a model: too few pairs, non-finite values, stamps that do not
/// increase, a rank-deficient regressor (names which input or state is not excited).
class SysIdError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Fits [A, B] to the log (seed Eq. 8). Throws SysIdError.
SysIdResult identify(const std::vector<FlightSample>& samples, const SysIdOptions& options = {});

/// Scores a model on a log (all pairs of the log, same scores as the hold-out's).
FitScore score_model(const LinearModel& model, const std::vector<FlightSample>& samples,
                     const SysIdOptions& options = {});

/// A human-readable multi-line report of a result (for the sysid command and the model file).
std::string describe(const SysIdResult& result);

}  // namespace mav::controller
