// The trajectory library (seed Sec. V-A): the 7^4 mother set's geometry and the greedy maximum
// dispersion pick of 78.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <random>
#include <set>

#include <opencv2/imgcodecs.hpp>

#include "mav_planner/library.hpp"
#include "mav_planner/library_io.hpp"
#include "mav_planner/library_plot.hpp"

namespace mav::planner {
namespace {

class MotherSetTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { mother_ = new std::vector<LibraryTrajectory>(build_mother_set(LibraryOptions{})); }
  static void TearDownTestSuite() { delete mother_; }
  static std::vector<LibraryTrajectory>* mother_;
};
std::vector<LibraryTrajectory>* MotherSetTest::mother_ = nullptr;

TEST(LibraryOptionsTest, DefaultCurvatureLimitIsTheYawRateBound) {
  const LibraryOptions o;
  // g tan(15 deg) / 1.5^2 = 1.168 /m; 0.6 / 1.5 = 0.4 /m: the yaw rate limits.
  EXPECT_NEAR(o.kappa_max_per_m(), 0.4, 1e-15);
  EXPECT_NEAR(kGravityMps2 * std::tan(o.max_bank_rad) / (1.5 * 1.5), 1.1681, 1e-3);
  EXPECT_EQ(o.mother_size(), 2401);
  EXPECT_EQ(o.samples_per_trajectory(), 21);
  EXPECT_EQ(straight_mother_index(o), 1200);
  EXPECT_NO_THROW(o.validate());
}

TEST(LibraryOptionsTest, RefusesBadValuesNamingTheKey) {
  auto refuses = [](LibraryOptions o, const char* key) {
    try {
      o.validate();
      ADD_FAILURE() << "accepted bad " << key;
    } catch (const config::ConfigError& e) {
      EXPECT_EQ(e.key(), key) << e.what();
    }
  };
  LibraryOptions o;
  o.choices = 6;
  refuses(o, "choices");
  o = {};
  o.spacing_m = 0.3;  // does not divide 1.25
  refuses(o, "spacing_m");
  o = {};
  o.budget = 2402;
  refuses(o, "budget");
  o = {};
  o.speed_mps = -1.0;
  refuses(o, "speed_mps");
  o = {};
  o.length_m = std::nan("");
  refuses(o, "length_m");
  o = {};
  o.choices = 15;
  o.segments = 8;
  refuses(o, "choices");  // 15^8 members: too many
}

TEST(LibraryOptionsTest, FromConfig) {
  const auto node = config::Node::from_string("speed_mps: 1.0\nbudget: 20\n", "lib.yaml");
  const LibraryOptions o = LibraryOptions::from_config(node);
  EXPECT_EQ(o.speed_mps, 1.0);
  EXPECT_EQ(o.budget, 20);
  EXPECT_EQ(o.choices, 7);
  EXPECT_THROW(LibraryOptions::from_config(config::Node::from_string("budgett: 3\n", "lib.yaml")), config::ConfigError);
  EXPECT_THROW(LibraryOptions::from_config(config::Node::from_string("segments: 0\n", "lib.yaml")), config::ConfigError);
}

TEST_F(MotherSetTest, HasAllMembersFiveMetresLongWithContinuousHeading) {
  const LibraryOptions o;
  const double kmax = o.kappa_max_per_m();
  ASSERT_EQ(mother_->size(), 2401u);
  std::set<std::vector<int>> step_sets;
  for (int m = 0; m < 2401; ++m) {
    const LibraryTrajectory& t = (*mother_)[m];
    ASSERT_EQ(t.mother_index, m);
    ASSERT_EQ(t.samples.size(), 21u);
    ASSERT_EQ(t.curvature_steps.size(), 4u);
    step_sets.insert(t.curvature_steps);
    for (double k : t.curvatures_per_m) EXPECT_LE(std::abs(k), kmax + 1e-15);
    EXPECT_EQ(t.samples[0].x_m, 0.0);
    EXPECT_EQ(t.samples[0].y_m, 0.0);
    EXPECT_EQ(t.samples[0].yaw_rad, 0.0);
    // Arc length rebuilt from the samples alone: each piece between samples is an arc whose
    // heading change dyaw and chord c give its length c * (dyaw/2) / sin(dyaw/2). The
    // heading change must be the segment's curvature times the spacing (continuous heading,
    // constant curvature) and the implied curvature within kappa_max.
    double arc_m = 0.0;
    for (std::size_t k = 1; k < t.samples.size(); ++k) {
      const TrajectorySample& a = t.samples[k - 1];
      const TrajectorySample& b = t.samples[k];
      EXPECT_NEAR(b.s_m - a.s_m, 0.25, 1e-15);
      const double kappa = t.curvatures_per_m[(k - 1) / 5];
      const double dyaw = b.yaw_rad - a.yaw_rad;
      EXPECT_NEAR(dyaw, kappa * 0.25, 1e-12) << "mother " << m << " sample " << k;
      EXPECT_LE(std::abs(dyaw) / 0.25, kmax + 1e-12);
      const double chord = std::hypot(b.x_m - a.x_m, b.y_m - a.y_m);
      const double half = 0.5 * dyaw;
      arc_m += std::abs(half) < 1e-12 ? chord : chord * half / std::sin(half);
      // The chord leaves along the mean heading of the piece (the arc's geometry).
      if (chord > 0.0) {
        EXPECT_NEAR(std::atan2(b.y_m - a.y_m, b.x_m - a.x_m), std::remainder(a.yaw_rad + half, 2 * std::numbers::pi), 1e-9);
      }
    }
    EXPECT_NEAR(arc_m, 5.0, 1e-9) << "mother " << m;
    EXPECT_NEAR(t.samples.back().s_m, 5.0, 1e-12);
  }
  EXPECT_EQ(step_sets.size(), 2401u);  // every curvature sequence exactly once

  const LibraryTrajectory& straight = (*mother_)[1200];
  for (const TrajectorySample& s : straight.samples) {
    EXPECT_EQ(s.y_m, 0.0);
    EXPECT_EQ(s.yaw_rad, 0.0);
    EXPECT_NEAR(s.x_m, s.s_m, 1e-15);
  }
  // The sharpest left turn: 5 m at 0.4 /m turns by 2 rad, ends on the 2.5 m circle.
  const LibraryTrajectory& left = (*mother_)[2400];
  EXPECT_NEAR(left.samples.back().yaw_rad, 2.0, 1e-12);
  EXPECT_NEAR(left.samples.back().x_m, std::sin(2.0) / 0.4, 1e-12);
  EXPECT_NEAR(left.samples.back().y_m, (1.0 - std::cos(2.0)) / 0.4, 1e-12);
}

TEST_F(MotherSetTest, DistanceIsAMetric) {
  const auto& a = (*mother_)[0];
  const auto& b = (*mother_)[1200];
  const auto& c = (*mother_)[2400];
  EXPECT_EQ(trajectory_distance_m(a, a), 0.0);
  EXPECT_DOUBLE_EQ(trajectory_distance_m(a, b), trajectory_distance_m(b, a));
  EXPECT_LE(trajectory_distance_m(a, c), trajectory_distance_m(a, b) + trajectory_distance_m(b, c) + 1e-12);
  // Mirror images are equally far from the straight line.
  EXPECT_NEAR(trajectory_distance_m(a, b), trajectory_distance_m(c, b), 1e-12);
}

TEST_F(MotherSetTest, MaxDispersionBeatsRandomPicks) {
  const std::vector<int> picks = max_dispersion_select(*mother_, 1200, 78);
  ASSERT_EQ(picks.size(), 78u);
  EXPECT_EQ(picks[0], 1200);
  EXPECT_EQ(std::set<int>(picks.begin(), picks.end()).size(), 78u);
  const double greedy = min_pairwise_distance_m(*mother_, picks);

  // Greedy max-min: each pick's distance to those before it never grows.
  double previous = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < picks.size(); ++i) {
    double d = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < i; ++j) d = std::min(d, trajectory_distance_m((*mother_)[picks[i]], (*mother_)[picks[j]]));
    EXPECT_LE(d, previous + 1e-12);
    previous = d;
  }
  EXPECT_NEAR(previous, greedy, 1e-12);

  std::mt19937 rng(7);
  std::vector<int> all(2401);
  for (int i = 0; i < 2401; ++i) all[i] = i;
  double best_random = 0.0;
  for (int draw = 0; draw < 20; ++draw) {
    std::shuffle(all.begin(), all.end(), rng);
    best_random = std::max(best_random, min_pairwise_distance_m(*mother_, std::vector<int>(all.begin(), all.begin() + 78)));
  }
  // The margin: maximum dispersion spreads the 78 at least 3x as far apart as the best of 20
  // random draws of 78.
  EXPECT_GE(greedy, 3.0 * best_random) << "greedy " << greedy << " m, best random " << best_random << " m";
  RecordProperty("greedy_min_distance_m", std::to_string(greedy));
  RecordProperty("best_random_min_distance_m", std::to_string(best_random));
}

TEST(LibraryTest, BuildIsDeterministicAndMatchesTheMotherSet) {
  const TrajectoryLibrary a = build_library(LibraryOptions{});
  const TrajectoryLibrary b = build_library(LibraryOptions{});
  ASSERT_EQ(a.size(), 78);
  EXPECT_EQ(a.mother_size, 2401);
  EXPECT_EQ(a.mother_indices, b.mother_indices);
  EXPECT_EQ(library_to_text(a), library_to_text(b));
  EXPECT_EQ(a.mother_indices[0], 1200);
  for (int k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a.trajectories[k].mother_index, a.mother_indices[k]);
    const LibraryTrajectory ref = make_mother_trajectory(a.options, a.mother_indices[k]);
    for (std::size_t j = 0; j < ref.samples.size(); ++j) {
      EXPECT_EQ(a.trajectories[k].samples[j].x_m, ref.samples[j].x_m);
      EXPECT_EQ(a.trajectories[k].samples[j].y_m, ref.samples[j].y_m);
    }
  }
  EXPECT_GT(a.min_pairwise_distance_m, 0.0);
  EXPECT_NEAR(a.max_reach_m, 5.0, 1e-12);  // the straight one reaches furthest
  EXPECT_EQ(a.distance(3, 3), 0.0);
  EXPECT_DOUBLE_EQ(a.distance(3, 5), trajectory_distance_m(a.trajectories[3], a.trajectories[5]));
}

TEST(LibraryTest, SmallerLibraries) {
  LibraryOptions o;
  o.segments = 2;
  o.choices = 3;
  o.budget = 9;
  const TrajectoryLibrary lib = build_library(o);
  EXPECT_EQ(lib.mother_size, 9);
  EXPECT_EQ(lib.size(), 9);
  EXPECT_EQ(lib.mother_indices[0], 4);
  // The next two picks are the extremes, left and right (the lower index first on the tie).
  EXPECT_EQ(lib.mother_indices[1], 0);
  EXPECT_EQ(lib.mother_indices[2], 8);
  EXPECT_THROW(max_dispersion_select(build_mother_set(o), 9, 3), std::out_of_range);
  EXPECT_THROW(max_dispersion_select(build_mother_set(o), 0, 10), std::invalid_argument);
}

TEST(LibraryPlotTest, WritesAPngWithTheMotherSetAndThePicks) {
  const TrajectoryLibrary lib = build_library(LibraryOptions{});
  const std::string path = ::testing::TempDir() + "/planner_library_plot.png";
  plot_library_png(lib, path);
  const cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 900);
  EXPECT_EQ(img.rows, 900);
  int grey = 0, colour = 0;
  for (int r = 0; r < img.rows; ++r) {
    for (int c = 0; c < img.cols; ++c) {
      const cv::Vec3b p = img.at<cv::Vec3b>(r, c);
      const int spread = std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]});
      if (spread > 60) ++colour;
      else if (p[0] == 205 && p[1] == 205 && p[2] == 205) ++grey;
    }
  }
  EXPECT_GT(grey, 1000);
  EXPECT_GT(colour, 5000);
  std::filesystem::remove(path);
  EXPECT_THROW(plot_library_png(lib, "/nonexistent-dir/x.png"), std::runtime_error);
  LibraryPlotOptions bad;
  bad.size_px = 10;
  EXPECT_THROW(plot_library_png(lib, path, bad), std::invalid_argument);
}

}  // namespace
}  // namespace mav::planner
