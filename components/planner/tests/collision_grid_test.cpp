// CollisionGrid: the slice distance field against brute force.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mav_planner/collision_grid.hpp"
#include "mav_planner/synthetic_forest.hpp"

namespace mav::planner {
namespace {

const Eigen::Vector3d kCentre(3.1, -2.3, 1.5);

TEST(CollisionGridTest, MatchesBruteForceOnLatticeVoxels) {
  SyntheticForestOptions fo;
  fo.trees = 30;
  const auto maps = make_synthetic_forest(fo, kCentre);
  std::vector<Eigen::Vector3f> voxels = maps[0];
  // Plus loose lattice voxels at all heights (some above/below the plane within the cap).
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> cell(-40, 40), level(0, 15);
  for (int i = 0; i < 200; ++i) {
    voxels.emplace_back((cell(rng) + 0.5f) * 0.2f, (cell(rng) + 0.5f) * 0.2f, (level(rng) + 0.5f) * 0.2f);
  }
  const CollisionGrid grid(voxels, 0.2, kCentre);
  EXPECT_DOUBLE_EQ(grid.cell_m(), 0.1);
  EXPECT_GT(grid.voxels_used(), 100u);
  std::uniform_real_distribution<double> pos(-6.0, 6.0);
  double max_err = 0.0;
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector3d p = kCentre + Eigen::Vector3d(pos(rng), pos(rng), 0.0);
    const float brute = brute_force_clearance_m(voxels, p, grid.cap_m());
    const float got = grid.clearance_m(p);
    EXPECT_LE(got, grid.cap_m() + 1e-6);
    EXPECT_NEAR(got, brute, grid.max_error_m() + 1e-4) << p.transpose();
    max_err = std::max(max_err, std::abs(double(got) - brute));
  }
  RecordProperty("max_error_m", std::to_string(max_err));
  // At a voxel's own horizontal position (a cell centre) the value is exact.
  for (std::size_t i = 0; i < voxels.size(); i += 97) {
    const Eigen::Vector3d p(voxels[i].x(), voxels[i].y(), kCentre.z());
    if (!grid.contains(p.x(), p.y())) continue;
    EXPECT_NEAR(grid.clearance_m(p), brute_force_clearance_m(voxels, p, grid.cap_m()), 1e-4);
  }
}

TEST(CollisionGridTest, MatchesBruteForceOffLattice) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pos(-7.0, 7.0), dz(-1.2, 1.2);
  std::vector<Eigen::Vector3f> voxels;
  for (int i = 0; i < 400; ++i) {
    voxels.emplace_back(static_cast<float>(kCentre.x() + pos(rng)), static_cast<float>(kCentre.y() + pos(rng)),
                        static_cast<float>(kCentre.z() + dz(rng)));
  }
  CollisionGridOptions o;
  o.clearance_cap_m = 1.5;
  o.max_cell_m = 0.07;
  const CollisionGrid grid(voxels, 0.2, kCentre, o);
  EXPECT_NEAR(grid.cell_m(), 0.2 / 3, 1e-12);
  std::uniform_real_distribution<double> q(-6.0, 6.0);
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector3d p = kCentre + Eigen::Vector3d(q(rng), q(rng), 0.0);
    // Off-lattice voxels move to the nearest cell centre: twice the on-lattice bound.
    EXPECT_NEAR(grid.clearance_m(p), brute_force_clearance_m(voxels, p, 1.5), 2.0 * grid.max_error_m() + 1e-4);
  }
}

TEST(CollisionGridTest, CountsVoxelsAboveAndBelowWithTheirHeight) {
  // One voxel 0.6 m above the plane, straight above (1, 0).
  const std::vector<Eigen::Vector3f> v = {Eigen::Vector3f(1.1f, 0.1f, 2.1f)};
  const CollisionGrid grid(v, 0.2, Eigen::Vector3d(0, 0, 1.5));
  EXPECT_NEAR(grid.clearance_m(1.1, 0.1), 0.6, 1e-5);
  EXPECT_NEAR(grid.clearance_m(1.1, 0.6), std::hypot(0.5, 0.6), 1e-4);
  EXPECT_NEAR(grid.clearance_m(-3.0, 0.0), 1.0, 1e-6);  // capped
  // A voxel beyond the cap above the plane does not count.
  const CollisionGrid high({Eigen::Vector3f(1.1f, 0.1f, 3.1f)}, 0.2, Eigen::Vector3d(0, 0, 1.5));
  EXPECT_EQ(high.voxels_used(), 0u);
  EXPECT_FLOAT_EQ(high.clearance_m(1.1, 0.1), 1.0f);
}

TEST(CollisionGridTest, VoxelsJustOutsideTheSquareCount) {
  // The square ends at x = 6; a voxel at x = 6.5 is 0.5 m from its edge.
  const CollisionGrid grid({Eigen::Vector3f(6.5f, 0.1f, 1.5f)}, 0.2, Eigen::Vector3d(0, 0.1, 1.5));
  EXPECT_EQ(grid.voxels_used(), 1u);
  EXPECT_NEAR(grid.clearance_m(6.0, 0.1), 0.5, 1e-4);
}

TEST(CollisionGridTest, EmptyOutsideAndBadInput) {
  const CollisionGrid empty({}, 0.2, kCentre);
  EXPECT_FLOAT_EQ(empty.clearance_m(kCentre.x() + 2.0, kCentre.y()), 1.0f);
  EXPECT_FALSE(empty.contains(kCentre.x() + 6.5, kCentre.y()));
  EXPECT_EQ(empty.clearance_m(kCentre.x() + 6.5, kCentre.y()), 0.0f);  // unknown is not clear
  EXPECT_EQ(empty.clearance_m(std::nan(""), 0.0), 0.0f);
  const CollisionGrid defaulted;
  EXPECT_FLOAT_EQ(defaulted.clearance_m(1.0, 1.0), 1.0f);

  const std::vector<Eigen::Vector3f> with_nan = {Eigen::Vector3f(NAN, 0, 0), Eigen::Vector3f(1.1f, 0.1f, 1.5f)};
  const CollisionGrid g(with_nan, 0.2, Eigen::Vector3d(0, 0, 1.5));
  EXPECT_EQ(g.points_rejected(), 1u);
  EXPECT_EQ(g.voxels_used(), 1u);
  EXPECT_NEAR(g.clearance_m(1.1, 0.1), 0.0, 1e-6);

  EXPECT_THROW(CollisionGrid({}, 0.0, kCentre), std::invalid_argument);
  EXPECT_THROW(CollisionGrid({}, 0.2, Eigen::Vector3d(NAN, 0, 0)), std::invalid_argument);
  CollisionGridOptions bad;
  bad.half_extent_m = -1.0;
  EXPECT_THROW(CollisionGrid({}, 0.2, kCentre, bad), config::ConfigError);
  EXPECT_THROW(CollisionGridOptions::from_config(config::Node::from_string("max_cell_m: 0\n", "g.yaml")),
               config::ConfigError);
}

}  // namespace
}  // namespace mav::planner
