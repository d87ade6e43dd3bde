// The controller step on the point-mass model in closed loop: tracks a line, the wind feed-forward
// removes the steady offset of a constant disturbance, the failsafe brakes, holds and releases,
// bad states and trajectories are refused and counted, an unstable design is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "mav_controller/controller.hpp"
#include "mav_controller/step_benchmark.hpp"

using namespace mav::controller;

namespace {

constexpr double kDt = 0.05;
constexpr std::int64_t kDtNs = 50'000'000;

LinearModel model() {
  StateVector sigma;
  sigma << 0.001, 0.001, 0.01, 0.01, 0.001;
  return point_mass_model(kDt, 0.3, 9.81, sigma);
}

Trajectory straight(std::int64_t stamp, double length_m = 30.0, double y = 0.0) {
  Trajectory t;
  t.stamp_t_ns = stamp;
  const int n = static_cast<int>(length_m / 0.5);
  for (int i = 0; i <= n; ++i) {
    TrajectoryPoint p;
    p.t_from_start_s = 0.5 * i / 1.5;
    p.pos_w_m = {0.5 * i, y, 1.5};
    p.vel_w_mps = {1.5, 0.0, 0.0};
    t.points.push_back(p);
  }
  return t;
}

/// The plant: the model itself (same A, B) plus a constant disturbance d per step, z from the
/// climb rate.
struct Plant {
  LinearModel m = model();
  StateVector x = StateVector::Zero();
  double z = 1.5;
  StateVector d = StateVector::Zero();
  std::int64_t t_ns = 0;

  VehicleStateInput state() const {
    VehicleStateInput s;
    s.t_ns = t_ns;
    s.pos_w_m = {x(kX), x(kY), z};
    s.vel_w_mps = {x(kVx), x(kVy), 0.0};
    s.yaw_rad = x(kYaw);
    return s;
  }
  void apply(const ControlOutput& o) {
    x = m.predict(x, o.u_world) + d;
    z += kDt * o.command.climb_rate_mps;
    t_ns += kDtNs;
  }
};

ControllerOptions options() {
  ControllerOptions o;
  o.trajectory_timeout_s = 1.0;
  return o;
}

}  // namespace

TEST(Controller, TracksAStraightLine) {
  Controller c(model(), options());
  Plant p;
  p.x(kY) = 0.5;  // start 0.5 m beside the path
  p.z = 1.0;
  double max_late = 0.0;
  for (int k = 0; k < 300; ++k) {
    c.on_state(p.state());
    if (k % 10 == 0) c.on_trajectory(straight(p.t_ns + 1, 30.0));
    const ControlOutput o = c.step(p.t_ns);
    ASSERT_EQ(o.mode, ControllerMode::kTracking) << k;
    if (k > 150) max_late = std::max(max_late, std::abs(p.x(kY)));
    p.apply(o);
  }
  EXPECT_LT(max_late, 0.01);
  EXPECT_NEAR(p.x(kVx), 1.5, 0.05);
  EXPECT_NEAR(p.z, 1.5, 0.01);
  EXPECT_NEAR(p.x(kYaw), 0.0, 1e-6);
}

TEST(Controller, WindFeedForwardRemovesSteadyOffset) {
  auto run = [](bool correct) {
    ControllerOptions o = options();
    o.wind_correction = correct;
    Controller c(model(), o);
    Plant p;
    p.d(kVy) = 0.04;  // 0.8 m/s^2 sideways
    p.d(kY) = 0.5 * 0.04 * kDt;
    double sum2 = 0.0;
    int n = 0;
    for (int k = 0; k < 400; ++k) {
      c.on_state(p.state());
      if (k % 10 == 0) c.on_trajectory(straight(p.t_ns + 1, 60.0));
      const ControlOutput o = c.step(p.t_ns);
      if (k > 200) {
        sum2 += p.x(kY) * p.x(kY);
        ++n;
        if (correct) {
          EXPECT_TRUE(o.wind.applied);
          EXPECT_NEAR(o.wind.bias(kVy), 0.04, 1e-3);
        }
      }
      p.apply(o);
    }
    return std::sqrt(sum2 / n);
  };
  const double without = run(false), with = run(true);
  EXPECT_GT(without, 0.02);
  EXPECT_LT(with, 0.1 * without);
}

TEST(Controller, SlowsDownIntoTheEndOfTheTrajectoryInsteadOfOvershooting) {
  Controller c(model(), options());
  Plant p;
  double max_x = 0.0;
  for (int k = 0; k < 400; ++k) {  // 20 s: 10 m at 1.5 m/s, then stopped at the end
    c.on_state(p.state());
    if (k % 10 == 0) {
      ASSERT_TRUE(c.on_trajectory(straight(p.t_ns + 1, 10.0)).ok());
    }
    p.apply(c.step(p.t_ns));
    max_x = std::max(max_x, p.x(kX));
  }
  EXPECT_LT(max_x, 10.3);                 // at most 30 cm past the last point
  EXPECT_NEAR(p.x(kX), 10.0, 0.1);        // and settled on it
  EXPECT_LT(std::abs(p.x(kVx)), 0.05);
}

TEST(Controller, FailsafeBrakesHoldsAndResumes) {
  Controller c(model(), options());
  Plant p;
  for (int k = 0; k < 60; ++k) {  // 3 s tracking, the last trajectory at k = 0
    c.on_state(p.state());
    if (k == 0) {
      ASSERT_TRUE(c.on_trajectory(straight(p.t_ns + 1)).ok());
    }
    const ControlOutput o = c.step(p.t_ns);
    if (k * kDt < 0.99) {
      EXPECT_EQ(o.mode, ControllerMode::kTracking) << k;
    }
    if (k * kDt > 1.01) {
      EXPECT_NE(o.mode, ControllerMode::kTracking) << k;
    }
    p.apply(o);
  }
  // Braking ended within 2 s of the timeout; now holding where it ended.
  ASSERT_EQ(c.mode(), ControllerMode::kHolding);
  const Eigen::Vector3d hold = c.hold_position_w_m();
  EXPECT_GT(hold.x(), 1.5);  // it was moving at 1.5 m/s when the trajectory went stale
  for (int k = 0; k < 200; ++k) {
    c.on_state(p.state());
    const ControlOutput o = c.step(p.t_ns);
    EXPECT_EQ(o.mode, ControllerMode::kHolding);
    p.apply(o);
  }
  EXPECT_LT((Eigen::Vector2d(p.x(kX), p.x(kY)) - hold.head<2>()).norm(), 0.05);
  EXPECT_LT(std::hypot(p.x(kVx), p.x(kVy)), 0.01);
  // A new trajectory from where it hovers: tracking again.
  c.on_state(p.state());
  Trajectory t = straight(p.t_ns + 1, 30.0);
  ASSERT_TRUE(c.on_trajectory(t).ok());
  EXPECT_EQ(c.step(p.t_ns).mode, ControllerMode::kTracking);
}

TEST(Controller, NoStateMeansLevelHover) {
  Controller c(model(), options());
  ControlOutput o = c.step(1);
  EXPECT_EQ(o.mode, ControllerMode::kNoState);
  EXPECT_EQ(o.command.roll_rad, 0.0);
  EXPECT_EQ(o.command.pitch_rad, 0.0);
  EXPECT_EQ(o.command.yaw_rate_radps, 0.0);
  EXPECT_EQ(o.command.climb_rate_mps, 0.0);
  Plant p;
  p.t_ns = 2;
  c.on_state(p.state());
  EXPECT_EQ(c.step(3).mode, ControllerMode::kHolding);  // at rest: braking ends at once
  // The state goes stale (0.25 s).
  EXPECT_EQ(c.step(3 + 300'000'000).mode, ControllerMode::kNoState);
  // A step at a time not after the last is refused.
  EXPECT_FALSE(c.step(3).step_accepted);
}

TEST(Controller, RefusesBadStatesAndTrajectories) {
  Controller c(model(), options());
  Plant p;
  p.t_ns = 100;
  ASSERT_EQ(c.on_state(p.state()), StateUpdateStatus::kOk);
  VehicleStateInput s = p.state();
  s.pos_w_m.x() = NAN;
  s.t_ns = 200;
  EXPECT_EQ(c.on_state(s), StateUpdateStatus::kNonFinite);
  s = p.state();
  EXPECT_EQ(c.on_state(s), StateUpdateStatus::kOutOfOrder);
  s.t_ns = 300;
  s.valid = false;
  EXPECT_EQ(c.on_state(s), StateUpdateStatus::kInvalid);
  EXPECT_EQ(c.rejected_states(), 3u);

  ASSERT_TRUE(c.on_trajectory(straight(10)).ok());
  Trajectory bad = straight(20);
  bad.points[2].t_from_start_s = -1.0;
  EXPECT_EQ(c.on_trajectory(bad).reason, TrajectoryRejection::kNonMonotonicTime);
  EXPECT_EQ(c.on_trajectory(straight(30, 30.0, 5.0)).reason, TrajectoryRejection::kJump);
  EXPECT_EQ(c.rejected_trajectories(), 2u);
  EXPECT_EQ(c.last_rejection(), TrajectoryRejection::kJump);
  EXPECT_EQ(c.trajectory()->stamp_t_ns, 10);  // the last good one is kept
}

TEST(Controller, CommandIsRotatedIntoTheBodyFrame) {
  // Facing world +y (yaw 90 deg), 1 m behind... a path along world +x: the world-frame demand is a
  // forward (+x) tilt, which at this heading is a positive body roll.
  Controller c(model(), options());
  Plant p;
  p.x(kYaw) = std::numbers::pi / 2;
  c.on_state(p.state());
  Trajectory t = straight(1);
  for (auto& pt : t.points) pt.yaw_rad = std::numbers::pi / 2;
  c.on_trajectory(t);
  const ControlOutput o = c.step(p.t_ns + 1);
  EXPECT_GT(o.u_world(kPitchW), 0.0);
  EXPECT_NEAR(o.command.roll_rad, o.u_world(kPitchW), 1e-12);
  EXPECT_NEAR(o.command.pitch_rad, -o.u_world(kRollW), 1e-12);
  EXPECT_EQ(o.command.yaw_mode, YawMode::kRate);
  EXPECT_EQ(o.command.vertical_mode, VerticalMode::kClimbRate);
  EXPECT_LE(std::hypot(o.u_world(0), o.u_world(1)), options().max_tilt_rad + 1e-12);
}

TEST(Controller, RefusesUnstableDesignAndBadOptions) {
  LinearModel m = model();
  m.B.setZero();
  EXPECT_THROW(Controller(m, options()), LqrError);
  ControllerOptions o = options();
  o.lookahead_m = -1.0;
  EXPECT_THROW(Controller(model(), o), mav::config::ConfigError);
  const auto node = mav::config::Node::from_string("lookahead_m: 1.5\nwind: {window_size: 30}\nq_diag: [1, 1, 1, 1, 1]\n", "c.yaml");
  const ControllerOptions r = ControllerOptions::from_config(node);
  EXPECT_EQ(r.lookahead_m, 1.5);
  EXPECT_EQ(r.wind.window_size, 30);
  EXPECT_THROW(ControllerOptions::from_config(mav::config::Node::from_string("lookahed_m: 1\n", "c.yaml")),
               mav::config::ConfigError);
  EXPECT_THROW(ControllerOptions::from_config(mav::config::Node::from_string("r_diag: [1, 0, 1]\n", "c.yaml")),
               mav::config::ConfigError);
}

TEST(Controller, BenchmarkFixtureRunsFullSteps) {
  StepBenchmark b(200);
  double s = 0.0;
  for (int i = 0; i < 100; ++i) s += std::abs(b.step_once());
  EXPECT_GT(s, 0.0);  // it commands something (the cost itself is measured, not asserted)
}

// A learned model with position coefficients (as the identification flight's position feedback
// leaves them, config/controller/model.yaml: A(vx, x) = -0.0025, A(vy, y) = -0.0027): the
// command must not depend on where in the world the same situation happens (the steady input
// would otherwise hold 0.0025 m/s per step per metre against a force that is not there).
TEST(Controller, CommandDoesNotDependOnWhereTheVehicleIs) {
  LinearModel coupled = model();
  coupled.A(kVx, kX) = -0.0025;
  coupled.A(kVy, kY) = -0.0027;
  coupled.A(kVx, kY) = 6e-5;
  coupled.A(kYaw, kY) = 2e-4;
  coupled.A(kX, kX) = 0.99993;
  ASSERT_GT(coupled.position_coupling(), 0.002);
  const LinearModel flown = Controller(coupled, options()).model();
  EXPECT_EQ(flown.position_coupling(), 0.0);
  EXPECT_EQ(flown.A.rightCols<3>(), coupled.A.rightCols<3>());  // velocity and yaw columns kept
  EXPECT_EQ(flown.B, coupled.B);

  // The same 2 s along a line at 1.5 m/s twice, the second 170 m from the first, with the wind
  // bias fed forward and not (it would absorb a position term after a window, hiding it).
  const Eigen::Vector3d offset(150.0, -80.0, 0.0);
  for (const bool correction : {true, false}) {
    ControllerOptions o = options();
    o.wind_correction = correction;
    std::vector<InputVector> u[2];
    for (int i = 0; i < 2; ++i) {
      Controller c(coupled, o);
      const Eigen::Vector3d shift = i == 0 ? Eigen::Vector3d::Zero() : offset;
      Plant p;
      p.m = coupled.position_invariant();  // the true plant does not care where it is
      p.x(kY) = 0.2;
      for (int k = 0; k < 40; ++k) {
        VehicleStateInput s = p.state();
        s.pos_w_m += shift;
        c.on_state(s);
        if (k % 2 == 0) {
          Trajectory t = straight(p.t_ns + 1, 10.0);
          for (auto& q : t.points) q.pos_w_m += shift;
          c.on_trajectory(t);
        }
        const ControlOutput out = c.step(p.t_ns);
        p.apply(out);
        u[i].push_back(out.u_world);
      }
      EXPECT_NEAR(p.x(kVx), 1.5, 0.1) << "flight " << i << ", correction " << correction;
    }
    double max_diff = 0.0;
    for (std::size_t k = 0; k < u[0].size(); ++k) max_diff = std::max(max_diff, (u[1][k] - u[0][k]).cwiseAbs().maxCoeff());
    EXPECT_LT(max_diff, 1e-9) << "correction " << correction;
  }
}

TEST(Controller, ReviseFliesANewTrajectoryAtOnceAndOnlyWithinTheGridInterval) {
  Controller c(model(), options());
  Plant p;
  for (int k = 0; k < 40; ++k) {  // 2 s along y = 0
    c.on_state(p.state());
    if (k % 10 == 0) {
      ASSERT_TRUE(c.on_trajectory(straight(p.t_ns + 1)).ok());
    }
    p.apply(c.step(p.t_ns));
  }
  c.on_state(p.state());
  const ControlOutput grid = c.step(p.t_ns);
  EXPECT_FALSE(c.revise(p.t_ns + 20'000'000).step_accepted);  // no trajectory since the step

  // A trajectory 2 m to the left arrives 20 ms into the interval: flown at once.
  ASSERT_TRUE(c.on_trajectory(straight(p.t_ns + 20'000'000, 30.0, 2.0)).ok());
  const ControlOutput now = c.revise(p.t_ns + 20'000'000);
  ASSERT_TRUE(now.step_accepted);
  EXPECT_EQ(now.mode, ControllerMode::kTracking);
  EXPECT_EQ(now.command.t_ns, p.t_ns + 20'000'000);
  EXPECT_GT(now.x_ref(kY), grid.x_ref(kY) + 1.0);  // the carrot is on the new line
  // The tilt towards it is rate limited over the 20 ms since the grid command, not a full step.
  EXPECT_LE(std::abs(now.u_world(kRollW) - grid.u_world(kRollW)), options().max_tilt_rate_radps * 0.020 + 1e-12);
  EXPECT_FALSE(c.revise(p.t_ns + 30'000'000).step_accepted);  // one revision per trajectory
  // The model is credited with 20 ms of the grid command and 30 ms of the revision's.
  const InputVector credited = 0.4 * grid.u_world + 0.6 * now.u_world;
  EXPECT_LT((c.credited_input() - credited).norm(), 1e-12);

  // A trajectory at or after the interval's end waits for the grid step.
  ASSERT_TRUE(c.on_trajectory(straight(p.t_ns + 30'000'000, 30.0, 2.0)).ok());
  EXPECT_FALSE(c.revise(p.t_ns + kDtNs).step_accepted);
  EXPECT_TRUE(c.step(p.t_ns + kDtNs).step_accepted);
}

TEST(Controller, ReviseWithoutAFreshStateSendsNothing) {
  Controller c(model(), options());
  Plant p;
  c.on_state(p.state());
  ASSERT_TRUE(c.on_trajectory(straight(1)).ok());
  EXPECT_EQ(c.step(0).mode, ControllerMode::kTracking);
  EXPECT_EQ(c.step(300'000'000).mode, ControllerMode::kNoState);  // the state is 0.3 s old
  ASSERT_TRUE(c.on_trajectory(straight(310'000'000)).ok());
  EXPECT_FALSE(c.revise(320'000'000).step_accepted);
}

TEST(Controller, WindEstimateStaysExactWhenEveryIntervalIsRevised) {
  // The plant credits each grid interval with the time-weighted mean of the commands flown in
  // it (what revise() assumes); the one-step error the estimator sees is then the disturbance
  // alone, so the bias converges to it as without revisions.
  Controller c(model(), options());
  Plant p;
  p.d(kVy) = 0.04;
  p.d(kY) = 0.5 * 0.04 * kDt;
  constexpr std::int64_t kRevisionNs = 20'000'000;  // 20 ms into every interval
  int revisions = 0;
  for (int k = 0; k < 300; ++k) {
    c.on_state(p.state());
    const ControlOutput first = c.step(p.t_ns);
    ASSERT_TRUE(c.on_trajectory(straight(p.t_ns + kRevisionNs, 60.0, 0.1 * (k % 2))).ok());
    const ControlOutput second = c.revise(p.t_ns + kRevisionNs);
    if (second.step_accepted) ++revisions;
    const double a = static_cast<double>(kRevisionNs) * 1e-9 / kDt;
    const InputVector u = second.step_accepted ? InputVector(a * first.u_world + (1.0 - a) * second.u_world)
                                               : first.u_world;
    p.x = p.m.predict(p.x, u) + p.d;
    p.z += kDt * first.command.climb_rate_mps;
    p.t_ns += kDtNs;
    if (k > 100) {
      EXPECT_TRUE(first.wind.applied) << k;
      EXPECT_NEAR(first.wind.bias(kVy), 0.04, 1e-9) << k;
      EXPECT_NEAR(first.wind.bias(kVx), 0.0, 1e-9) << k;
    }
  }
  EXPECT_GT(revisions, 290);
}
