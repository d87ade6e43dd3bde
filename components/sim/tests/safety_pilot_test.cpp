// The safety pilot (seed Sec. VI-C interventions): the straight-line contact prediction against
// known answers, each trigger on a hand-made truth, and whole flights through the Simulation —
// straight at a trunk (takeover before contact, back-off, hand-back, the distance counted),
// past a trunk (nothing), and with the pilot off (the crash it would have prevented).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "mav_sim/safety_pilot.hpp"
#include "mav_sim/simulation.hpp"
#include "sim_test_util.hpp"

using namespace mav;

namespace {

/// Flat ground at z = 0 with one trunk of radius 0.3 m at (x, y).
world::Forest one_tree_forest(double x_m, double y_m) {
  world::ForestOptions fo;
  fo.ground_amplitude_m = 0.0;
  world::Tree t;
  t.id = 0;
  t.base_xy_m = {x_m, y_m};
  t.radius_m = 0.3;
  t.height_m = 10.0;
  return world::Forest(fo, {t}, world::GroundModel());
}

/// The constant pitch whose steady speed in still air is v (drag balance, quadrotor_params.hpp).
sim::AttitudeSetpoint forward_at(double v_mps, const sim::QuadrotorParams& p = {}) {
  sim::AttitudeSetpoint s = sim::AttitudeSetpoint::level_hover();
  s.pitch_rad = std::atan((p.drag_linear_kgps * v_mps + p.drag_quadratic_kgpm * v_mps * v_mps) /
                          (p.mass_kg * p.gravity_mps2));
  return s;
}

sim::SimulationOptions with_pilot(bool enabled) {
  sim::SimulationOptions o;
  o.safety_pilot.enabled = enabled;
  return o;
}

/// Gap from the vehicle's sphere (0.25 m) to the trunk (0.3 m) at (x, y), horizontally.
double trunk_gap_m(const sim::TruthSample& t, double x_m, double y_m) {
  return (t.p_world_m.head<2>() - Eigen::Vector2d(x_m, y_m)).norm() - 0.55;
}

sim::TruthSample truth_at(const Eigen::Vector3d& p, const Eigen::Vector3d& v, std::int64_t t_ns = 0) {
  sim::TruthSample t;
  t.t_ns = t_ns;
  t.p_world_m = p;
  t.v_world_mps = v;
  return t;
}

}  // namespace

TEST(PredictContact, StraightLineKnownAnswers) {
  const world::Forest forest = one_tree_forest(5.0, 0.0);
  // Along a line through the trunk's axis the gap falls linearly: touch at x = 5 - 0.55.
  const auto trunk = sim::predict_contact(forest, {0, 0, 1.5}, {2, 0, 0}, 0.25, 3.0, 0.05);
  ASSERT_TRUE(trunk.hit);
  EXPECT_NEAR(trunk.time_s, 4.45 / 2.0, 1e-9);
  EXPECT_EQ(trunk.obstacle_id, 0u);
  EXPECT_FALSE(sim::predict_contact(forest, {0, 0, 1.5}, {2, 0, 0}, 0.25, 2.2, 0.05).hit);
  // Sinking at 1 m/s from 1.5 m: the sphere reaches the ground at z = 0.25 after 1.25 s.
  const auto ground = sim::predict_contact(forest, {0, 0, 1.5}, {0, 0, -1}, 0.25, 2.0, 0.05);
  ASSERT_TRUE(ground.hit);
  EXPECT_NEAR(ground.time_s, 1.25, 1e-9);
  EXPECT_EQ(ground.obstacle_id, world::kGroundId);
  // Passing with a 0.2 m gap, hovering, and already touching.
  EXPECT_FALSE(sim::predict_contact(forest, {0, 0.75, 1.5}, {2, 0, 0}, 0.25, 5.0, 0.05).hit);
  EXPECT_FALSE(sim::predict_contact(forest, {4.0, 0, 1.5}, {0, 0, 0}, 0.25, 5.0, 0.05).hit);
  const auto touching = sim::predict_contact(forest, {4.46, 0, 1.5}, {0, 0, 0}, 0.25, 5.0, 0.05);
  EXPECT_TRUE(touching.hit);
  EXPECT_EQ(touching.time_s, 0.0);
}

TEST(PredictContact, FastVehicleDoesNotStepOverAThinTrunk) {
  // 20 m/s with 0.05 s samples would be 1 m apart; the sample spacing is capped at r/2.
  world::ForestOptions fo;
  fo.ground_amplitude_m = 0.0;
  world::Tree t;
  t.base_xy_m = {5.0, 0.0};
  t.radius_m = 0.05;
  const world::Forest forest(fo, {t}, world::GroundModel());
  const auto hit = sim::predict_contact(forest, {0, 0.2, 1.5}, {20, 0, 0}, 0.25, 0.5, 0.05);
  ASSERT_TRUE(hit.hit);
  EXPECT_EQ(hit.obstacle_id, 0u);
}

TEST(SafetyPilot, TriggersOnHandMadeTruths) {
  const world::Forest forest = one_tree_forest(5.0, 0.0);
  sim::SafetyPilotOptions o;
  o.enabled = true;
  const auto reason_of = [&](const sim::TruthSample& truth) -> std::optional<sim::InterventionReason> {
    sim::SafetyPilot pilot(o, 0.25);
    if (!pilot.update(truth, forest)) return std::nullopt;
    EXPECT_TRUE(pilot.in_control());
    EXPECT_EQ(pilot.interventions(), 1u);
    return pilot.events().back().reason;
  };
  // 1.5 m/s with 0.6 m to go: 0.4 s to contact.
  EXPECT_EQ(reason_of(truth_at({3.85, 0, 1.5}, {1.5, 0, 0})), sim::InterventionReason::kTimeToContact);
  // 0.9 m to go: 0.6 s, not yet.
  EXPECT_EQ(reason_of(truth_at({3.55, 0, 1.5}, {1.5, 0, 0})), std::nullopt);
  // 4 cm from the trunk: creeping towards it (0.04 s * 0.05 m/s: no contact within 0.5 s)...
  EXPECT_EQ(reason_of(truth_at({4.41, 0, 1.5}, {0.05, 0, 0})), sim::InterventionReason::kClearance);
  // ...or moving away from it.
  EXPECT_EQ(reason_of(truth_at({4.41, 0, 1.5}, {-0.05, 0, 0})), std::nullopt);
  sim::TruthSample touching = truth_at({4.45, 0, 1.5}, {0, 0, 0});
  touching.in_contact = true;
  EXPECT_EQ(reason_of(touching), sim::InterventionReason::kContact);
  // Disabled: watches but never takes over.
  sim::SafetyPilot off(sim::SafetyPilotOptions{}, 0.25);
  EXPECT_FALSE(off.update(truth_at({3.85, 0, 1.5}, {1.5, 0, 0}), forest));
  EXPECT_EQ(off.interventions(), 0u);
}

TEST(SafetyPilot, AVehicleThatHoversWithoutProgressIsHelpedBackTheWayItCame) {
  const world::Forest forest = one_tree_forest(50.0, 20.0);  // far away: only the stuck trigger
  sim::SafetyPilotOptions o;
  o.enabled = true;
  o.stuck_after_s = 10.0;
  o.stuck_radius_m = 1.0;
  sim::SafetyPilot pilot(o, 0.25);
  const std::int64_t s_ns = 1'000'000'000;
  // Flies 5 m along +x in 5 s, then hovers at x = 5 with a little drift.
  std::int64_t t = 0;
  for (; t <= 5 * s_ns; t += s_ns / 10) EXPECT_FALSE(pilot.update(truth_at({1e-9 * t, 0, 1.5}, {1, 0, 0}, t), forest));
  for (; t < 14 * s_ns; t += s_ns / 10)
    EXPECT_FALSE(pilot.update(truth_at({5.0 + 0.1 * std::sin(1e-9 * t), 0, 1.5}, {0, 0, 0}, t), forest)) << t;
  // The last anchor was set when it passed x = 5 (t = 5 s): stuck from t = 15 s.
  for (; t < 15 * s_ns; t += s_ns / 10) pilot.update(truth_at({5.0, 0, 1.5}, {0, 0, 0}, t), forest);
  ASSERT_TRUE(pilot.update(truth_at({5.0, 0, 1.5}, {0, 0, 0}, t), forest));
  EXPECT_EQ(pilot.events().back().reason, sim::InterventionReason::kStuck);
  EXPECT_EQ(sim::to_string(sim::InterventionReason::kStuck), "stuck");
  // Back toward where it was before it stopped (x = 4), 1 m.
  EXPECT_NEAR(pilot.target_world_m().x(), 4.0, 1e-6);
  EXPECT_NEAR(pilot.target_world_m().y(), 0.0, 1e-6);
  // Off by default.
  sim::SafetyPilotOptions d;
  d.enabled = true;
  sim::SafetyPilot never(d, 0.25);
  for (std::int64_t u = 0; u < 100 * s_ns; u += s_ns) EXPECT_FALSE(never.update(truth_at({0, 0, 1.5}, {0, 0, 0}, u), forest));
}

TEST(SafetyPilot, BackOffTargetAndSetpoint) {
  const world::Forest forest = one_tree_forest(5.0, 0.0);
  sim::SafetyPilotOptions o;
  o.enabled = true;
  sim::SafetyPilot pilot(o, 0.25);
  const auto sp = pilot.update(truth_at({3.85, 0, 1.5}, {1.5, 0, 0}), forest);
  ASSERT_TRUE(sp);
  // One metre back along the approach, at the takeover height.
  EXPECT_NEAR((pilot.target_world_m() - Eigen::Vector3d(2.85, 0, 1.5)).norm(), 0.0, 1e-12);
  // Full brake: nose up at the pilot's tilt limit, heading held, height held.
  EXPECT_NEAR(sp->pitch_rad, -o.max_tilt_rad, 1e-9);
  EXPECT_NEAR(sp->roll_rad, 0.0, 1e-12);
  EXPECT_EQ(sp->yaw_mode, sim::YawMode::kAngle);
  EXPECT_EQ(sp->vertical_mode, sim::VerticalMode::kClimbRate);
  EXPECT_EQ(sp->climb_rate_mps, 0.0);
  // A low takeover climbs to min_height_agl_m; settled at the target: handed back.
  sim::SafetyPilot low(o, 0.25);
  ASSERT_TRUE(low.update(truth_at({3.85, 0, 0.5}, {1.5, 0, 0}), forest));
  EXPECT_NEAR(low.target_world_m().z(), 1.0, 1e-12);
  EXPECT_FALSE(low.update(truth_at(low.target_world_m(), {0, 0, 0}, 1'000'000'000), forest));
  EXPECT_FALSE(low.in_control());
  EXPECT_EQ(low.timed_out_handbacks(), 0u);
}

TEST(SafetyPilot, AutonomousDistanceCountsOnlyWhatTheSoftwareFlew) {
  const world::Forest forest = one_tree_forest(50.0, 0.0);
  sim::SafetyPilotOptions o;
  o.enabled = true;
  sim::SafetyPilot pilot(o, 0.25);
  // 3-4-5 steps: the horizontal path length, the height change ignored.
  EXPECT_FALSE(pilot.update(truth_at({0, 0, 1.5}, {0, 0, 0}, 0), forest));
  EXPECT_FALSE(pilot.update(truth_at({3, 4, 2.5}, {0, 0, 0}, 1), forest));
  EXPECT_DOUBLE_EQ(pilot.autonomous_distance_m(), 5.0);
  // Take over (touching the ground), fly 2 m under control, hand back, fly 1 m.
  sim::TruthSample down = truth_at({3, 4, 0.25}, {0, 0, 0}, 2);
  down.in_contact = true;
  ASSERT_TRUE(pilot.update(down, forest));
  EXPECT_DOUBLE_EQ(pilot.events().back().autonomous_distance_m, 5.0);
  EXPECT_EQ(pilot.events().back().obstacle_id, world::kGroundId);
  EXPECT_TRUE(pilot.update(truth_at({5, 4, 1.5}, {0, 0, 0}, 3), forest));
  EXPECT_FALSE(pilot.update(truth_at(pilot.target_world_m(), {0, 0, 0}, 4), forest));
  EXPECT_DOUBLE_EQ(pilot.autonomous_distance_m(), 5.0);
  EXPECT_FALSE(pilot.update(truth_at(pilot.target_world_m() + Eigen::Vector3d(1, 0, 0), {0, 0, 0}, 5), forest));
  EXPECT_DOUBLE_EQ(pilot.autonomous_distance_m(), 6.0);
}

TEST(SafetyPilot, TakesOverBeforeATrunkBacksOffAndHandsBack) {
  constexpr double kTreeX = 15.0;
  sim::Simulation s(with_pilot(true), one_tree_forest(kTreeX, 0.0));
  const double start_x = s.truth().p_world_m.x();
  std::optional<sim::TruthSample> takeover, handback, before;
  double min_gap = 1e9;
  const std::uint64_t accepted_at_start = s.guard().accepted_count();
  std::uint64_t accepted_at_takeover = 0;
  std::vector<sim::InterventionEvent> events;
  for (int i = 0; i < 200 * 30 && !handback; ++i) {
    s.submit_command(forward_at(1.5));  // the flight software insists, the guard accepts it
    const sim::TruthSample t = s.advance();
    min_gap = std::min(min_gap, trunk_gap_m(t, kTreeX, 0.0));
    for (const auto& e : s.take_interventions()) events.push_back(e);
    if (t.pilot_in_control && !takeover) {
      takeover = t;
      accepted_at_takeover = s.guard().accepted_count();
    }
    if (!t.pilot_in_control && takeover) handback = t;
    if (!takeover) before = t;
  }
  ASSERT_TRUE(takeover && handback && before);
  EXPECT_TRUE(s.take_contacts().empty());
  EXPECT_EQ(s.contact_count(), 0u);
  EXPECT_GT(min_gap, 0.0);
  EXPECT_GT(s.guard().accepted_count(), accepted_at_takeover);  // accepted while not flown
  EXPECT_GT(accepted_at_takeover, accepted_at_start);
  EXPECT_EQ(s.safety_pilot().interventions(), 1u);
  ASSERT_EQ(events.size(), 1u);
  const sim::InterventionEvent& e = events.front();
  EXPECT_EQ(e.reason, sim::InterventionReason::kTimeToContact);
  EXPECT_EQ(e.obstacle_id, 0u);
  EXPECT_EQ(e.t_ns, takeover->t_ns);
  EXPECT_NEAR(e.speed_mps, 1.5, 0.1);
  // Decided at 0.5 s to contact: about 0.75 m from the trunk.
  EXPECT_NEAR(trunk_gap_m(*takeover, kTreeX, 0.0), 0.75, 0.1);
  // The autonomous distance is the straight path flown before the takeover.
  EXPECT_NEAR(e.autonomous_distance_m, takeover->p_world_m.x() - start_x, 0.1);
  EXPECT_DOUBLE_EQ(s.safety_pilot().autonomous_distance_m(), e.autonomous_distance_m);
  // Backed off a metre along the approach, at the same height, nearly stopped.
  EXPECT_GE(takeover->p_world_m.x() - handback->p_world_m.x(), 0.8);
  EXPECT_NEAR(handback->p_world_m.y(), 0.0, 0.05);
  EXPECT_NEAR(handback->p_world_m.z(), takeover->p_world_m.z(), 0.15);
  EXPECT_LE(handback->v_world_mps.norm(), 0.15 + 1e-9);
  EXPECT_EQ(s.safety_pilot().timed_out_handbacks(), 0u);
  EXPECT_NEAR(sim::yaw_of(handback->q_world_body), 0.0, 0.02);
  EXPECT_TRUE(s.take_interventions().empty());

  // Handed back: the software hovers; the distance grows again, no new intervention.
  for (int i = 0; i < 200; ++i) {
    s.submit_command(sim::AttitudeSetpoint::level_hover());
    EXPECT_FALSE(s.advance().pilot_in_control);
  }
  EXPECT_EQ(s.safety_pilot().interventions(), 1u);
  EXPECT_GT(s.safety_pilot().autonomous_distance_m(), e.autonomous_distance_m);
}

TEST(SafetyPilot, SoftwareThatKeepsFlyingAtTheTrunkIsStoppedEachTime) {
  constexpr double kTreeX = 8.0;
  sim::Simulation s(with_pilot(true), one_tree_forest(kTreeX, 0.0));
  double min_gap = 1e9;
  for (int i = 0; i < 200 * 30; ++i) {
    s.submit_command(forward_at(1.5));
    min_gap = std::min(min_gap, trunk_gap_m(s.advance(), kTreeX, 0.0));
  }
  EXPECT_EQ(s.contact_count(), 0u);
  EXPECT_GT(min_gap, 0.0);
  EXPECT_GE(s.safety_pilot().interventions(), 2u);
  for (const auto& e : s.safety_pilot().events()) EXPECT_EQ(e.obstacle_id, 0u);
}

TEST(SafetyPilot, PassingATrunkWithAClearGapIsNoIntervention) {
  constexpr double kTreeX = 10.0, kTreeY = 1.55;  // 1 m between the sphere and the bark
  sim::Simulation s(with_pilot(true), one_tree_forest(kTreeX, kTreeY));
  const double start_x = s.truth().p_world_m.x();
  double min_gap = 1e9;
  for (int i = 0; i < 200 * 20; ++i) {
    s.submit_command(forward_at(1.5));
    const auto t = s.advance();
    EXPECT_FALSE(t.pilot_in_control) << "step " << i;
    min_gap = std::min(min_gap, trunk_gap_m(t, kTreeX, kTreeY));
  }
  const auto t = s.truth();
  EXPECT_GT(t.p_world_m.x(), kTreeX + 3.0);  // really went past it
  EXPECT_NEAR(min_gap, 1.0, 0.05);
  EXPECT_EQ(s.safety_pilot().interventions(), 0u);
  EXPECT_TRUE(s.take_interventions().empty());
  EXPECT_EQ(s.contact_count(), 0u);
  EXPECT_NEAR(s.safety_pilot().autonomous_distance_m(), t.p_world_m.x() - start_x, 0.01);
}

TEST(SafetyPilot, DisabledTheVehicleHitsTheTrunk) {
  constexpr double kTreeX = 15.0;
  sim::Simulation s(with_pilot(false), one_tree_forest(kTreeX, 0.0));
  std::vector<sim::ContactEvent> contacts;
  for (int i = 0; i < 200 * 20; ++i) {
    s.submit_command(forward_at(1.5));
    EXPECT_FALSE(s.advance().pilot_in_control);
    for (const auto& c : s.take_contacts()) contacts.push_back(c);
  }
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_EQ(contacts.front().obstacle_id, 0u);
  EXPECT_NEAR(contacts.front().speed_mps, 1.5, 0.1);
  EXPECT_EQ(s.safety_pilot().interventions(), 0u);
  EXPECT_TRUE(s.take_interventions().empty());
}

TEST(SafetyPilot, FlightsWithThePilotAreBitwiseRepeatable) {
  sim::SimulationOptions o = with_pilot(true);
  o.wind.seed = 4;
  o.wind.gusts.enabled = true;
  o.wind.gusts.rate_per_s = 1.0;
  o.wind.dryden.enabled = true;
  world::ForestOptions fo;  // the paper's dense condition
  fo.x_max_m = 60;
  fo.y_min_m = -20;
  fo.y_max_m = 20;
  sim::Simulation a(o, world::generate_forest(fo));
  sim::Simulation b(o, world::generate_forest(fo));
  for (int i = 0; i < 200 * 25; ++i) {
    a.submit_command(forward_at(1.5));
    b.submit_command(forward_at(1.5));
    const auto ta = a.advance();
    const auto tb = b.advance();
    ASSERT_EQ(ta.p_world_m, tb.p_world_m) << "step " << i;
    ASSERT_EQ(ta.q_world_body.coeffs(), tb.q_world_body.coeffs());
    ASSERT_EQ(ta.pilot_in_control, tb.pilot_in_control);
  }
  ASSERT_EQ(a.safety_pilot().interventions(), b.safety_pilot().interventions());
  EXPECT_EQ(a.safety_pilot().autonomous_distance_m(), b.safety_pilot().autonomous_distance_m());
  EXPECT_EQ(a.contact_count(), b.contact_count());
  // The forest is dense enough that 25 s straight ahead meets a trunk.
  EXPECT_GE(a.safety_pilot().interventions(), 1u);
}

TEST(SafetyPilotOptions, RefusedWithKeyAndRange) {
  using sim::testing::error_of;
  sim::SafetyPilotOptions o;
  EXPECT_NO_THROW(o.validate());
  o.time_to_contact_s = 0.0;
  EXPECT_NE(error_of([&] { o.validate(); }).find("key 'time_to_contact_s': expected a number in (0, 10]"),
            std::string::npos)
      << error_of([&] { o.validate(); });
  o = {};
  o.prediction_step_s = 0.8;
  EXPECT_NE(error_of([&] { o.validate(); }).find("prediction_step_s': expected at most time_to_contact_s (0.5)"),
            std::string::npos)
      << error_of([&] { o.validate(); });
  o = {};
  o.back_off_m = std::nan("");
  EXPECT_NE(error_of([&] { o.validate(); }).find("back_off_m"), std::string::npos);
  o = {};
  o.max_tilt_rad = 1.5;
  EXPECT_NE(error_of([&] { o.validate(); }).find("max_tilt_rad"), std::string::npos);
  EXPECT_NE(error_of([] { sim::SafetyPilot(sim::SafetyPilotOptions{}, -0.1); }).find("vehicle_radius_m"),
            std::string::npos);

  // From YAML, under the simulation's `safety_pilot:` key.
  const auto good = config::Node::from_string(
      "safety_pilot:\n  enabled: true\n  back_off_m: 2.0\n  time_to_contact_s: 0.8\n", "sim.yaml");
  const sim::SimulationOptions so = sim::SimulationOptions::from_config(good);
  EXPECT_TRUE(so.safety_pilot.enabled);
  EXPECT_EQ(so.safety_pilot.back_off_m, 2.0);
  EXPECT_EQ(so.safety_pilot.time_to_contact_s, 0.8);
  EXPECT_FALSE(sim::SimulationOptions{}.safety_pilot.enabled);
  const std::string typo = error_of([] {
    sim::SimulationOptions::from_config(config::Node::from_string("safety_pilot:\n  backoff_m: 2\n", "sim.yaml"));
  });
  EXPECT_NE(typo.find("backoff_m"), std::string::npos) << typo;
  const std::string range = error_of([] {
    sim::SimulationOptions::from_config(
        config::Node::from_string("safety_pilot:\n  cooldown_s: -1\n", "sim.yaml"));
  });
  EXPECT_NE(range.find("sim.yaml"), std::string::npos) << range;
  EXPECT_NE(range.find("cooldown_s"), std::string::npos) << range;
  const std::string cross = error_of([] {
    sim::SimulationOptions::from_config(
        config::Node::from_string("safety_pilot:\n  time_to_contact_s: 0\n", "sim.yaml"));
  });
  EXPECT_NE(cross.find("safety_pilot.time_to_contact_s"), std::string::npos) << cross;
}
