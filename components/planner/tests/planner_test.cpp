// Multi-hypothesis trajectory choice (seed Sec. IV-C, V-A).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "mav_planner/planner.hpp"
#include "mav_planner/planner_bench.hpp"
#include "mav_planner/synthetic_forest.hpp"

namespace mav::planner {
namespace {

constexpr double kRes = 0.2;

class PlannerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { lib_ = new TrajectoryLibrary(build_library(LibraryOptions{})); }
  static void TearDownTestSuite() { delete lib_; }

  static std::vector<Eigen::Vector3f> column(double x, double y, double radius = 0.15) {
    std::vector<Eigen::Vector3f> v;
    add_trunk_voxels({x, y}, radius, 0.0, 6.0, kRes, v);
    return v;
  }
  PlanRequest ahead() const {
    PlanRequest r;
    r.pos_w_m = {0.0, 0.0, 1.5};
    r.goal_w_m = {30.0, 0.0, 1.5};
    return r;
  }
  static TrajectoryLibrary* lib_;
  PlannerOptions options_;
};
TrajectoryLibrary* PlannerTest::lib_ = nullptr;

TEST_F(PlannerTest, FreeSpaceFliesStraightAtTheGoal) {
  const PlanResult r = plan_from_points(*lib_, ahead(), {{}, {}, {}}, kRes, options_);
  ASSERT_TRUE(r.safe);
  EXPECT_EQ(r.library_index, 0);
  EXPECT_EQ(r.mother_index, 1200);
  EXPECT_EQ(r.hypotheses_used, 3);
  for (double p : r.collision_probability) EXPECT_EQ(p, 0.0);
}

TEST_F(PlannerTest, ObstacleOnTheStraightPathIsAvoidedByAClearNeighbour) {
  const auto trunk = column(2.5, 0.1);
  const PlanResult r = plan_from_points(*lib_, ahead(), {trunk, trunk, trunk}, kRes, options_);
  EXPECT_EQ(r.collision_probability[0], 1.0);
  EXPECT_TRUE(r.collides[0][0] && r.collides[0][1] && r.collides[0][2]);
  ASSERT_TRUE(r.safe);
  ASSERT_NE(r.library_index, 0);
  EXPECT_EQ(r.collision_probability[r.library_index], 0.0);
  for (int h = 0; h < 3; ++h) EXPECT_GE(r.min_clearance_m[r.library_index][h], options_.vehicle_radius_m);
  // A neighbour of the straight line: it swerves and still ends near the straight end point.
  const TrajectorySample& end = lib_->trajectories[r.library_index].samples.back();
  EXPECT_GT(end.x_m, 4.0);
  EXPECT_LT(std::abs(end.y_m), 1.5);
  EXPECT_LT(lib_->distance(r.library_index, 0), 0.6);
  // The chosen one's points really are clear of the trunk by the radius.
  for (const PlannedPoint& p : r.trajectory) {
    for (const auto& v : trunk) {
      const double d = (v.cast<double>() - p.pos_w_m).norm();
      EXPECT_GE(d, options_.vehicle_radius_m - CollisionGrid(trunk, kRes, ahead().pos_w_m).max_error_m());
    }
  }
}

TEST_F(PlannerTest, TheNearHypothesisAloneIsHedgedByMultiAndMissedBySingle) {
  const auto trunk = column(2.5, 0.1);
  const std::vector<std::vector<Eigen::Vector3f>> maps = {{}, trunk, {}};

  const PlanResult multi = plan_from_points(*lib_, ahead(), maps, kRes, options_);
  ASSERT_TRUE(multi.safe);
  EXPECT_NEAR(multi.collision_probability[0], 1.0 / 3.0, 1e-12);
  EXPECT_FALSE(multi.collides[0][kMeanHypothesis]);
  EXPECT_TRUE(multi.collides[0][kNearHypothesis]);
  EXPECT_NE(multi.library_index, 0);
  EXPECT_EQ(multi.collision_probability[multi.library_index], 0.0);

  PlannerOptions single = options_;
  single.hypotheses = HypothesisUse::kSingle;
  const PlanResult one = plan_from_points(*lib_, ahead(), maps, kRes, single);
  ASSERT_TRUE(one.safe);
  EXPECT_EQ(one.hypotheses_used, 1);
  EXPECT_EQ(one.library_index, 0);  // the mean map is clear: it flies into the near map's trunk
  EXPECT_EQ(one.collision_probability[0], 0.0);
  EXPECT_FALSE(one.collides[0][kNearHypothesis]);  // not looked at
}

TEST_F(PlannerTest, EverythingBlockedMeansNoSafeTrajectory) {
  // A ring of trunks 1.2 m around the vehicle, no gap wider than the vehicle.
  std::vector<Eigen::Vector3f> ring;
  for (int i = 0; i < 24; ++i) {
    const double a = 2.0 * std::numbers::pi * i / 24;
    const auto t = column(1.2 * std::cos(a), 1.2 * std::sin(a));
    ring.insert(ring.end(), t.begin(), t.end());
  }
  const PlanResult r = plan_from_points(*lib_, ahead(), {ring, ring, ring}, kRes, options_);
  EXPECT_FALSE(r.safe);
  EXPECT_EQ(r.library_index, -1);
  EXPECT_EQ(r.mother_index, -1);
  EXPECT_TRUE(r.trajectory.empty());
  for (double p : r.collision_probability) EXPECT_EQ(p, 1.0);

  // Blocked in two of three hypotheses is above the default 0.5: no safe trajectory either;
  // in one of three it is flown.
  EXPECT_FALSE(plan_from_points(*lib_, ahead(), {ring, ring, {}}, kRes, options_).safe);
  const PlanResult one_of_three = plan_from_points(*lib_, ahead(), {{}, ring, {}}, kRes, options_);
  EXPECT_TRUE(one_of_three.safe);
  EXPECT_NEAR(one_of_three.collision_probability[one_of_three.library_index], 1.0 / 3.0, 1e-12);
}

TEST_F(PlannerTest, GoalToTheLeftTurnsLeft) {
  PlanRequest r = ahead();
  r.goal_w_m = {0.0, 20.0, 1.5};
  const PlanResult res = plan_from_points(*lib_, r, {{}, {}, {}}, kRes, options_);
  ASSERT_TRUE(res.safe);
  const TrajectorySample& end = lib_->trajectories[res.library_index].samples.back();
  EXPECT_GT(end.y_m, 2.0);
  EXPECT_GT(end.yaw_rad, 1.0);
  for (const auto& c : lib_->trajectories[res.library_index].curvatures_per_m) EXPECT_GE(c, 0.0);
  // Mirror: goal to the right turns right.
  r.goal_w_m = {0.0, -20.0, 1.5};
  const PlanResult right = plan_from_points(*lib_, r, {{}, {}, {}}, kRes, options_);
  EXPECT_LT(lib_->trajectories[right.library_index].samples.back().y_m, -2.0);
}

TEST_F(PlannerTest, WorldFrameOutput) {
  PlanRequest r;
  r.pos_w_m = {10.0, -3.0, 1.7};
  r.heading_rad = 2.8;
  r.goal_w_m = r.pos_w_m + 30.0 * Eigen::Vector3d(std::cos(3.0), std::sin(3.0), 0.0);  // slightly left of the heading
  PlannerOptions o = options_;
  o.speed_mps = 1.2;
  const PlanResult res = plan_from_points(*lib_, r, {{}, {}, {}}, kRes, o);
  ASSERT_TRUE(res.safe);
  const LibraryTrajectory& t = lib_->trajectories[res.library_index];
  ASSERT_EQ(res.trajectory.size(), t.samples.size());
  EXPECT_EQ(res.trajectory[0].pos_w_m, r.pos_w_m);
  EXPECT_EQ(res.trajectory[0].t_from_start_s, 0.0);
  const double c = std::cos(2.8), s = std::sin(2.8);
  for (std::size_t k = 0; k < res.trajectory.size(); ++k) {
    const PlannedPoint& p = res.trajectory[k];
    const TrajectorySample& q = t.samples[k];
    EXPECT_NEAR(p.t_from_start_s, k * 0.25 / 1.2, 1e-12);
    if (k > 0) {
      EXPECT_GT(p.t_from_start_s, res.trajectory[k - 1].t_from_start_s);
    }
    EXPECT_NEAR(p.pos_w_m.x(), 10.0 + c * q.x_m - s * q.y_m, 1e-12);
    EXPECT_NEAR(p.pos_w_m.y(), -3.0 + s * q.x_m + c * q.y_m, 1e-12);
    EXPECT_EQ(p.pos_w_m.z(), 1.7);
    EXPECT_NEAR(std::remainder(p.yaw_rad - (2.8 + q.yaw_rad), 2 * std::numbers::pi), 0.0, 1e-12);
    EXPECT_GT(p.yaw_rad, -std::numbers::pi);
    EXPECT_LE(p.yaw_rad, std::numbers::pi);
    EXPECT_NEAR(p.vel_w_mps.norm(), 1.2, 1e-12);
    EXPECT_NEAR(std::atan2(p.vel_w_mps.y(), p.vel_w_mps.x()), p.yaw_rad, 1e-12);
    EXPECT_EQ(p.vel_w_mps.z(), 0.0);
  }
  EXPECT_GT(t.samples.back().yaw_rad, 0.0);  // the goal is to the left of the heading
}

TEST_F(PlannerTest, OnlySpaceTheCameraHasSeenIsFree) {
  // Goal 90 deg to the left, no obstacle anywhere: without a field of view the sharpest left
  // turn wins; with +-0.6 rad every sample beyond 1 m stays inside the view, and a trajectory
  // leaving it counts as colliding in all three hypotheses.
  PlanRequest r = ahead();
  r.goal_w_m = {0.0, 30.0, 1.5};
  const PlanResult free_turn = plan_from_points(*lib_, r, {{}, {}, {}}, kRes, options_);
  ASSERT_TRUE(free_turn.safe);
  const auto max_bearing = [&](int index) {
    double m = 0.0;
    for (const TrajectorySample& q : lib_->trajectories[index].samples)
      if (std::hypot(q.x_m, q.y_m) > 1.0) m = std::max(m, std::abs(std::atan2(q.y_m, q.x_m)));
    return m;
  };
  EXPECT_GT(max_bearing(free_turn.library_index), 0.6);
  PlannerOptions o = options_;
  o.field_of_view_half_rad = 0.6;
  const PlanResult seen = plan_from_points(*lib_, r, {{}, {}, {}}, kRes, o);
  ASSERT_TRUE(seen.safe);
  EXPECT_LE(max_bearing(seen.library_index), 0.6);
  EXPECT_GT(lib_->trajectories[seen.library_index].samples.back().y_m, 0.5);  // still turns toward the goal
  EXPECT_EQ(seen.collision_probability[free_turn.library_index], 1.0);
  // The view follows the yaw, not the library's heading: looking left, the left turn is seen.
  r.view_yaw_rad = 1.0;
  const PlanResult looking_left = plan_from_points(*lib_, r, {{}, {}, {}}, kRes, o);
  EXPECT_EQ(looking_left.collision_probability[0], 1.0);  // straight ahead is outside that view
}

TEST_F(PlannerTest, WeightedCollisionTradesANearMapGrazeAgainstTheGoal) {
  // A trunk on the straight path in the near map only (P = 1/3 for the straight line): the
  // literal rule swerves around it; weighted, the straight line wins when the swerve costs more
  // than weight_collision / 3, and the swerve wins again when the weight is high.
  const auto trunk = column(3.0, 0.0);
  const PlanResult literal = plan_from_points(*lib_, ahead(), {{}, trunk, {}}, kRes, options_);
  ASSERT_TRUE(literal.safe);
  EXPECT_EQ(literal.collision_probability[literal.library_index], 0.0);
  EXPECT_NEAR(literal.collision_probability[0], 1.0 / 3.0, 1e-12);
  PlannerOptions cheap = options_;
  cheap.weight_collision = 0.03;  // a graze costs 0.01: less than any swerve's cost
  const PlanResult weighted = plan_from_points(*lib_, ahead(), {{}, trunk, {}}, kRes, cheap);
  ASSERT_TRUE(weighted.safe);
  EXPECT_EQ(weighted.library_index, 0);
  PlannerOptions heavy = options_;
  heavy.weight_collision = 1000.0;
  const PlanResult hedged = plan_from_points(*lib_, ahead(), {{}, trunk, {}}, kRes, heavy);
  EXPECT_EQ(hedged.library_index, literal.library_index);
  // Never above max_collision_probability: blocked in two maps stays blocked.
  const PlanResult two = plan_from_points(*lib_, ahead(), {trunk, trunk, {}}, kRes, cheap);
  ASSERT_TRUE(two.safe);
  EXPECT_LE(two.collision_probability[two.library_index], 0.5);
}

TEST_F(PlannerTest, SmoothnessPrefersThePreviousChoice) {
  // Goal dead ahead but the straight line blocked: left and right swerves mirror each other;
  // the previous choice breaks the tie towards its own side.
  const auto trunk = column(2.5, 0.0);
  PlanRequest r = ahead();
  const PlanResult first = plan_from_points(*lib_, r, {trunk, trunk, trunk}, kRes, options_);
  ASSERT_TRUE(first.safe);
  const double side = lib_->trajectories[first.library_index].samples.back().y_m;
  // Find the chosen one's mirror image among the library (steps negated).
  std::vector<int> mirrored_steps = lib_->trajectories[first.library_index].curvature_steps;
  for (int& s : mirrored_steps) s = -s;
  int mirror = -1;
  for (int j = 0; j < lib_->size(); ++j) {
    if (lib_->trajectories[j].curvature_steps == mirrored_steps) mirror = j;
  }
  ASSERT_GE(mirror, 0);
  r.previous_index = mirror;
  const PlanResult second = plan_from_points(*lib_, r, {trunk, trunk, trunk}, kRes, options_);
  ASSERT_TRUE(second.safe);
  EXPECT_LT(lib_->trajectories[second.library_index].samples.back().y_m * side, 0.0);
  EXPECT_GT(second.costs[first.library_index].smoothness, 0.0);
}

TEST_F(PlannerTest, RefusesBadRequestsClearly) {
  const std::vector<CollisionGrid> grids = {CollisionGrid({}, kRes, ahead().pos_w_m)};
  PlanRequest r = ahead();
  r.previous_index = 78;
  EXPECT_THROW(plan(*lib_, r, grids, options_), std::invalid_argument);
  r = ahead();
  r.heading_rad = NAN;
  EXPECT_THROW(plan(*lib_, r, grids, options_), std::invalid_argument);
  EXPECT_THROW(plan(*lib_, ahead(), {}, options_), std::invalid_argument);
  EXPECT_THROW(plan(*lib_, ahead(), {grids[0], grids[0], grids[0], grids[0]}, options_), std::invalid_argument);
  // A grid built elsewhere does not cover the library here.
  r = ahead();
  r.pos_w_m.x() += 2.0;
  try {
    (void)plan(*lib_, r, grids, options_);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("does not cover"), std::string::npos) << e.what();
  }
  r = ahead();
  r.pos_w_m.z() += 0.5;
  EXPECT_THROW(plan(*lib_, r, grids, options_), std::invalid_argument);
  PlannerOptions fast = options_;
  fast.speed_mps = 2.0;
  try {
    (void)plan(*lib_, ahead(), grids, fast);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("design speed"), std::string::npos) << e.what();
  }
  EXPECT_THROW(plan(TrajectoryLibrary{}, ahead(), grids, options_), std::invalid_argument);
  EXPECT_THROW(plan_from_points(*lib_, ahead(), {}, kRes, options_), std::invalid_argument);
}

TEST(PlannerOptionsTest, ValidateAndFromConfig) {
  EXPECT_NO_THROW(PlannerOptions{}.validate());
  const auto node = config::Node::from_string(
      "vehicle_radius_m: 0.4\nhypotheses: single\nmax_collision_probability: 0\ngrid:\n  half_extent_m: 7\n", "p.yaml");
  const PlannerOptions o = PlannerOptions::from_config(node);
  EXPECT_EQ(o.vehicle_radius_m, 0.4);
  EXPECT_EQ(o.hypotheses, HypothesisUse::kSingle);
  EXPECT_EQ(o.max_collision_probability, 0.0);
  EXPECT_EQ(o.grid.half_extent_m, 7.0);
  EXPECT_THROW(PlannerOptions::from_config(config::Node::from_string("hypotheses: all\n", "p.yaml")), config::ConfigError);
  EXPECT_THROW(PlannerOptions::from_config(config::Node::from_string("radius: 1\n", "p.yaml")), config::ConfigError);
  PlannerOptions bad;
  bad.grid.clearance_cap_m = 0.5;  // below 0.35 + 0.3
  try {
    bad.validate();
    ADD_FAILURE();
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(e.key(), "grid.clearance_cap_m");
  }
  bad = {};
  bad.max_collision_probability = 1.5;
  EXPECT_THROW(bad.validate(), config::ConfigError);
}

TEST_F(PlannerTest, BenchEntryRunsOnASyntheticForest) {
  const auto maps = make_synthetic_forest(SyntheticForestOptions{}, ahead().pos_w_m);
  ASSERT_EQ(maps.size(), 3u);
  EXPECT_GT(maps[0].size(), 1000u);
  const PlannerBenchResult b = bench_planner(*lib_, ahead(), maps, kRes, options_, 3);
  EXPECT_EQ(b.iterations, 3);
  EXPECT_EQ(b.trajectories, 78);
  EXPECT_EQ(b.hypotheses, 3);
  EXPECT_GT(b.voxels_in_band, 0u);
  EXPECT_GE(b.total.max_ms, b.total.median_ms);
  EXPECT_THROW(bench_planner(*lib_, ahead(), maps, kRes, options_, 0), std::invalid_argument);
  const TimingStats s = timing_stats({3.0, 1.0, 2.0, 10.0});
  EXPECT_EQ(s.median_ms, 2.5);
  EXPECT_EQ(s.p95_ms, 10.0);
  EXPECT_EQ(s.max_ms, 10.0);
  EXPECT_EQ(s.mean_ms, 4.0);
}

}  // namespace
}  // namespace mav::planner
