// System identification (seed Eq. 8): exact recovery of a known linear system from noise-free
// data, within 5 % from noisy data, gaps and yaw wrap handled, unexcited inputs refused.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "mav_controller/sysid.hpp"

using namespace mav::controller;

namespace {

/// A known system: the point mass plus some cross-coupling so that every entry matters.
LinearModel truth_model() {
  LinearModel m = point_mass_model(0.05, 0.4);
  m.A(kVx, kVy) = 0.01;
  m.A(kVy, kVx) = -0.02;
  m.B(kVx, kRollW) = 0.05;
  m.B(kYaw, kPitchW) = 0.002;
  return m;
}

/// Flies the system with a weak stabilising feedback plus a seeded random excitation held for
/// 1-10 steps; process noise of sigma (per state) added to every step.
std::vector<FlightSample> simulate(const LinearModel& m, int n, double sigma_v, std::uint64_t seed,
                                   bool wrap_yaw = false, bool excite_yaw = true) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::normal_distribution<double> nrm(0.0, 1.0);
  std::vector<FlightSample> out;
  StateVector x = StateVector::Zero();
  InputVector exc = InputVector::Zero();
  int hold = 0;
  for (int k = 0; k < n; ++k) {
    if (hold-- <= 0) {
      exc << 0.15 * uni(rng), 0.15 * uni(rng), excite_yaw ? 0.8 * uni(rng) : 0.0;
      hold = 1 + static_cast<int>(rng() % 10);
    }
    InputVector u = exc;
    u(kRollW) += 0.05 * x(kVy) + 0.01 * x(kY);
    u(kPitchW) += -0.05 * x(kVx) - 0.01 * x(kX);
    FlightSample s;
    s.t_ns = static_cast<std::int64_t>(k) * 50'000'000LL;
    s.x = x;
    if (wrap_yaw) s.x(kYaw) = wrap_angle_rad(x(kYaw));
    s.u = u;
    out.push_back(s);
    StateVector noise;
    noise << 0.05 * sigma_v * nrm(rng), 0.05 * sigma_v * nrm(rng), sigma_v * nrm(rng), sigma_v * nrm(rng),
        0.1 * sigma_v * nrm(rng);
    x = m.predict(x, u) + noise;
  }
  return out;
}

double rel_error(const LinearModel& a, const LinearModel& b) {
  Eigen::Matrix<double, 5, 8> ta, tb;
  ta << a.A, a.B;
  tb << b.A, b.B;
  return (ta - tb).norm() / tb.norm();
}

}  // namespace

TEST(SysId, RecoversNoiseFreeSystemExactly) {
  const LinearModel m = truth_model();
  const SysIdResult r = identify(simulate(m, 2000, 0.0, 1));
  EXPECT_EQ(r.rank, 8);
  EXPECT_NEAR(r.model.dt_s, 0.05, 1e-12);
  EXPECT_LT((r.model.A - m.A).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((r.model.B - m.B).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT(r.residual_rms.maxCoeff(), 1e-9);
  EXPECT_EQ(r.fit_pairs, 1600);  // 1999 pairs, the last 20 % (399) held out
  EXPECT_EQ(r.holdout.pairs, 399);
  EXPECT_LT(r.holdout.one_step_nrmse.maxCoeff(), 1e-6);
  EXPECT_GT(r.holdout.one_step_r2.minCoeff(), 1.0 - 1e-9);
  EXPECT_LT(r.holdout.multi_step_nrmse.maxCoeff(), 1e-6);
}

TEST(SysId, RecoversNoisySystemWithinFivePercent) {
  const LinearModel m = truth_model();
  const SysIdResult r = identify(simulate(m, 20000, 0.01, 2));
  EXPECT_LT(rel_error(r.model, m), 0.05);
  // The dominant entries individually: the velocity response to the tilts and the yaw rate.
  EXPECT_NEAR(r.model.B(kVx, kPitchW), m.B(kVx, kPitchW), 0.05 * std::abs(m.B(kVx, kPitchW)));
  EXPECT_NEAR(r.model.B(kVy, kRollW), m.B(kVy, kRollW), 0.05 * std::abs(m.B(kVy, kRollW)));
  EXPECT_NEAR(r.model.B(kYaw, kYawRate), m.B(kYaw, kYawRate), 0.05 * m.B(kYaw, kYawRate));
  EXPECT_NEAR(r.model.A(kVx, kVx), m.A(kVx, kVx), 0.05 * m.A(kVx, kVx));
  // The calm-error statistics are the process noise: sigma_v on the velocity rows.
  EXPECT_NEAR(std::sqrt(r.model.calm_error.variance(kVx)), 0.01, 0.001);
  EXPECT_NEAR(r.model.calm_error.mean(kVx), 0.0, 0.001);
  EXPECT_GT(r.holdout.one_step_r2(kVx), 0.5);
}

TEST(SysId, SkipsGapsAndUnwrapsYaw) {
  const LinearModel m = truth_model();
  // Yaw ramps through +-pi several times; the log has it wrapped.
  auto s = simulate(m, 3000, 0.0, 3, /*wrap_yaw=*/true);
  double max_abs_yaw = 0.0;
  for (const auto& f : s) max_abs_yaw = std::max(max_abs_yaw, std::abs(f.x(kYaw)));
  ASSERT_LE(max_abs_yaw, std::numbers::pi);
  // Remove 10 samples in the middle: a gap of 11 steps that must not be fitted across.
  s.erase(s.begin() + 1500, s.begin() + 1510);
  const SysIdResult r = identify(s);
  EXPECT_EQ(r.gaps, 1);
  EXPECT_LT((r.model.A - m.A).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((r.model.B - m.B).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(SysId, RefusesUnexcitedInputAndBadData) {
  const LinearModel m = truth_model();
  try {
    identify(simulate(m, 2000, 0.0, 4, false, /*excite_yaw=*/false));
    FAIL() << "expected SysIdError";
  } catch (const SysIdError& e) {
    EXPECT_NE(std::string(e.what()).find("rank"), std::string::npos) << e.what();
  }
  auto s = simulate(m, 200, 0.0, 5);
  EXPECT_THROW(identify({s.begin(), s.begin() + 20}), SysIdError);  // too few pairs
  auto nan = s;
  nan[7].x(kVx) = NAN;
  EXPECT_THROW(identify(nan), SysIdError);
  auto order = s;
  order[9].t_ns = order[8].t_ns;
  EXPECT_THROW(identify(order), SysIdError);
}

// The attitude loop's lag, which the 5-state model leaves out: the plant responds to the previous
// step's command. With position feedback in the excitation a free fit explains that lag with the
// position (A(vx, x) != 0, a force that grows with the distance flown); the fit keeps A's position
// columns at e_x, e_y whatever the data.
TEST(SysId, PositionColumnsAreStructuralUnderAnUnmodelledLag) {
  const LinearModel m = truth_model();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::vector<FlightSample> log;
  StateVector x = StateVector::Zero();
  InputVector exc = InputVector::Zero(), u_prev = InputVector::Zero();
  int hold = 0;
  for (int k = 0; k < 4000; ++k) {
    if (hold-- <= 0) {
      exc << 0.15 * uni(rng), 0.15 * uni(rng), 0.8 * uni(rng);
      hold = 1 + static_cast<int>(rng() % 10);
    }
    InputVector u = exc;
    u(kRollW) += 0.05 * x(kVy) + 0.05 * x(kY);
    u(kPitchW) += -0.05 * x(kVx) - 0.05 * x(kX);
    log.push_back({static_cast<std::int64_t>(k) * 50'000'000LL, x, u});
    x = m.predict(x, 0.5 * (u + u_prev));  // half of the command acts a step late
    u_prev = u;
  }
  const SysIdResult r = identify(log);
  EXPECT_EQ(r.rank, 8);
  EXPECT_EQ(r.model.position_coupling(), 0.0);
  EXPECT_EQ(r.model.A.col(kX), StateVector::Unit(kX));
  EXPECT_EQ(r.model.A.col(kY), StateVector::Unit(kY));
  // Still the plant's response to a tilt and its integrators.
  EXPECT_NEAR(r.model.B(kVx, kPitchW), m.B(kVx, kPitchW), 0.3 * m.B(kVx, kPitchW));
  EXPECT_NEAR(r.model.A(kX, kVx), m.A(kX, kVx), 0.05 * m.A(kX, kVx));
}

TEST(SysId, ScoreOfTheTrueModelIsPerfect) {
  const LinearModel m = truth_model();
  const FitScore f = score_model(m, simulate(m, 500, 0.0, 6));
  EXPECT_EQ(f.pairs, 499);
  EXPECT_LT(f.one_step_nrmse.maxCoeff(), 1e-9);
  EXPECT_LT(f.multi_step_nrmse.maxCoeff(), 1e-9);
}
