#include "mav_geometry/pose_history.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace mav::geometry {
namespace {

Eigen::Isometry3d pose(double x, double yaw_rad) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, 0.0, 1.5);
  return T;
}

TEST(PoseHistory, InterpolatesTranslationLinearlyAndRotationBySlerp) {
  PoseHistory h;
  ASSERT_EQ(h.add(1'000, pose(0.0, 0.0)), PoseSampleStatus::kAccepted);
  ASSERT_EQ(h.add(3'000, pose(2.0, 1.0)), PoseSampleStatus::kAccepted);
  const auto T = h.at(1'500, 0);
  ASSERT_TRUE(T);
  EXPECT_NEAR(T->translation().x(), 0.5, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(T->linear()).angle(), 0.25, 1e-12);  // a quarter of the way: 0.25 rad
}

TEST(PoseHistory, ExtrapolatesOnlyWithinTheAllowance) {
  PoseHistory h;
  h.add(1'000, pose(0.0, 0.0));
  h.add(2'000, pose(1.0, 0.0));
  EXPECT_TRUE(h.at(2'400, 500));
  EXPECT_FALSE(h.at(2'600, 500));
  EXPECT_TRUE(h.at(600, 500));
  EXPECT_FALSE(h.at(400, 500));
  EXPECT_NEAR(h.at(2'400, 500)->translation().x(), 1.0, 1e-12);  // held, not extrapolated
  EXPECT_FALSE(PoseHistory().at(0, 1'000'000));
}

TEST(PoseHistory, RefusesNonFiniteAndOutOfOrderAndStaysBounded) {
  PoseHistory h(4);
  Eigen::Isometry3d bad = pose(0.0, 0.0);
  bad.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(h.add(1, bad), PoseSampleStatus::kNonFinite);
  EXPECT_EQ(h.add(10, pose(0, 0)), PoseSampleStatus::kAccepted);
  EXPECT_EQ(h.add(10, pose(1, 0)), PoseSampleStatus::kOutOfOrder);
  EXPECT_EQ(h.add(5, pose(1, 0)), PoseSampleStatus::kOutOfOrder);
  for (int i = 1; i <= 10; ++i) h.add(10 + i, pose(i, 0));
  EXPECT_EQ(h.size(), 4u);
  EXPECT_EQ(*h.oldest_t_ns(), 17);
  EXPECT_EQ(*h.newest_t_ns(), 20);
}

}  // namespace
}  // namespace mav::geometry
