// The simulator loop: the excitation flight is reproducible from its seed and identifies a model
// with the physics' signs and scale; the identified model flies the course in calm air; the wind
// evaluation's correction beats the original model on a windy flight; a long receding-horizon
// flight in the simulator's gusty wind holds the planned speed 180 m from where the model was learned.
#include <gtest/gtest.h>

#include <cmath>

#include "mav_controller/sysid.hpp"
#include "mav_controller_eval/receding_horizon.hpp"
#include "mav_controller_eval/sim_loop.hpp"

using namespace mav::controller;

namespace {

const SysIdResult& identified() {
  static const SysIdResult r = [] {
    eval::ExcitationOptions o;
    o.duration_s = 120.0;
    o.seed = 5;
    return identify(eval::run_excitation(o));
  }();
  return r;
}

}  // namespace

TEST(Eval, ExcitationIsReproducible) {
  eval::ExcitationOptions o;
  o.duration_s = 5.0;
  const auto a = eval::run_excitation(o), b = eval::run_excitation(o);
  ASSERT_EQ(a.size(), 100u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].x, b[i].x);
    ASSERT_EQ(a[i].u, b[i].u);
  }
  o.seed = 2;
  EXPECT_NE(eval::run_excitation(o)[50].u, a[50].u);
}

TEST(Eval, SysIdFindsThePhysics) {
  const SysIdResult& r = identified();
  const double dt = r.model.dt_s;
  EXPECT_NEAR(dt, 0.05, 1e-9);
  // Velocity response to a world tilt: ~g dt less the attitude loop's lag, positive pitch -> +x,
  // positive roll -> -y; the yaw row integrates the yaw-rate command.
  EXPECT_GT(r.model.B(kVx, kPitchW), 0.2 * 9.81 * dt);
  EXPECT_LT(r.model.B(kVx, kPitchW), 1.2 * 9.81 * dt);
  EXPECT_LT(r.model.B(kVy, kRollW), -0.2 * 9.81 * dt);
  EXPECT_NEAR(r.model.B(kYaw, kYawRate), dt, 0.5 * dt);
  // Velocity persists from step to step: drag (k1 / m = 0.3 /s) would give 0.985, but the
  // attitude loop's lag, which the seed's 5-state model leaves out, biases it towards (and a
  // little past) 1: the command keeps accelerating the vehicle for a step after it changes.
  EXPECT_NEAR(r.model.A(kVx, kVx), 1.0, 0.02);
  EXPECT_NEAR(r.model.A(kVy, kVy), 1.0, 0.02);
  EXPECT_NEAR(r.model.A(kX, kVx), dt, 0.2 * dt);
  // One-step velocity increments are explained to R^2 ~0.6-0.7 (the same unmodelled lag);
  // positions almost exactly.
  EXPECT_GT(r.holdout.one_step_r2(kVx), 0.5);
  EXPECT_GT(r.holdout.one_step_r2(kVy), 0.5);
  EXPECT_GT(r.holdout.one_step_r2(kX), 0.99);
  EXPECT_GT(r.holdout.one_step_r2(kYaw), 0.6);
  EXPECT_LT(r.holdout.multi_step_nrmse(kVx), 0.5);
}

TEST(Eval, CalmCourseAndWindCorrection) {
  const LinearModel& m = identified().model;
  const Trajectory course = eval::make_course(4);
  eval::CourseOptions calm;
  const auto c = eval::fly_course(m, {}, course, calm);
  EXPECT_TRUE(c.completed);
  EXPECT_LT(c.rmse_m, 0.3);
  EXPECT_EQ(c.contacts, 0u);

  eval::CourseOptions windy;
  windy.wind = eval::eval_wind(7, Eigen::Vector3d(0.0, 3.0, 0.0), 0.0);  // steady 3 m/s crosswind
  const auto w = eval::fly_course(m, {}, course, windy);
  const auto we = eval::wind_evaluation(m, w);
  ASSERT_GT(we.rows.size(), 100u);
  // The original model's vy error is shifted by the wind (seed Fig. 8b), the corrected one is not.
  EXPECT_GT(we.mean_error_original(kVy), 0.02);
  EXPECT_LT(std::abs(we.mean_error_corrected(kVy)), 0.3 * we.mean_error_original(kVy));
  EXPECT_GT(we.fraction_better, 0.6);
}

// The closed loop's speed runaway (2.5-3.7 m/s at a 1.5 m/s reference after ~50 s of flight): a
// fresh 5 m trajectory from the vehicle every 0.1 s, 120 s along a 180 m path with turns, in the
// wind of config/sim/sim.yaml, with and without the wind bias fed forward, on the identified
// model and on it with the position coefficients an identification with position feedback
// leaves (config/controller/model.yaml's). Before the controller flew the model
// position-invariant, the steady input grew with the distance flown (0.0025 m/s per step per m
// in the model) and the speed ran away once the bias was not applied.
TEST(Eval, RecedingHorizonFlightHoldsTheSpeedFarFromTheOrigin) {
  LinearModel coupled = identified().model;
  coupled.A(kVx, kX) = -0.0025;
  coupled.A(kVy, kY) = -0.0027;
  coupled.A(kVy, kX) = 4.5e-4;
  coupled.A(kYaw, kY) = 2e-4;
  eval::RecedingHorizonOptions o;
  o.duration_s = 120.0;
  o.wind = eval::deploy_wind(3);
  const Trajectory guide = eval::make_guide_path(200.0);
  const LinearModel* models[] = {&identified().model, &coupled};
  for (const LinearModel* m : models) {
    for (const bool correction : {true, false}) {
      ControllerOptions c;
      c.wind_correction = correction;
      const auto r = eval::fly_receding_horizon(*m, c, guide, o, /*settle_s=*/5.0);
      const std::string what = std::string(m == &coupled ? "coupled model" : "identified model") +
                               (correction ? ", correction on" : ", correction off");
      EXPECT_GT(r.distance_m, 165.0) << what;
      EXPECT_NEAR(r.mean_speed_mps, 1.5, 0.15) << what;
      EXPECT_LT(r.max_speed_mps, 1.5 * 1.3) << what;
      EXPECT_LT(r.rms_speed_error_mps, 0.2) << what;
      EXPECT_LT(r.fraction_saturated, 0.05) << what;
      EXPECT_EQ(r.rejected_trajectories, 0u) << what;
      EXPECT_EQ(r.contacts, 0u) << what;
    }
  }
}
