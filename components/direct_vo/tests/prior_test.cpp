// The IMU rotation prior (seed Eq. 4-5): the gyro preintegrated between two frames of a rotate
// path gives the true camera rotation; gaps make it unavailable; the metric-position buffer
// interpolates; the scale estimator follows the paper's rule.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "mav_direct_vo/direct_vo.hpp"
#include "mav_direct_vo/sample_buffers.hpp"
#include "mav_direct_vo/scale_estimator.hpp"
#include "mav_geometry/se3.hpp"
#include "mav_sensors/path_spec.hpp"

namespace mav::direct_vo {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(ImuPrior, RotatePathRotationBetweenFramesMatchesTruth) {
  const sensors::PathSpec path = sensors::PathSpec::parse("rotate:yaw_rate_deg=120,duration=8");
  GyroBuffer gyro;
  const std::int64_t dt_ns = 5'000'000;  // 200 Hz, true rates (noise-free gyro)
  for (std::int64_t t = 0; t <= 4'000'000'000; t += dt_ns) {
    ASSERT_EQ(gyro.add(t, sensors::path_state_at(path, 1e-9 * t).omega_body_radps), SampleStatus::kAccepted);
  }
  const Eigen::Matrix3d R_body_cam = DirectVoOptions::default_T_body_cam().linear();
  double worst = 0.0;
  // Frame pairs at 15 Hz, including the peak-rate instants (8 deg between frames).
  for (int i = 0; i < 45; ++i) {
    const std::int64_t t0 = i * 66'666'667LL, t1 = (i + 1) * 66'666'667LL;
    const auto dR = gyro.rotation_between(t0, t1, 50'000'000, Eigen::Vector3d::Zero());
    ASSERT_TRUE(dR.has_value()) << i;
    const Eigen::Matrix3d R0 = sensors::path_state_at(path, 1e-9 * t0).q_world_body.toRotationMatrix();
    const Eigen::Matrix3d R1 = sensors::path_state_at(path, 1e-9 * t1).q_world_body.toRotationMatrix();
    const Eigen::Matrix3d truth_body = R0.transpose() * R1;
    worst = std::max(worst, geometry::rotation_angle_rad(dR->transpose() * truth_body));
    // In the camera frame: R_cam0_cam1 = R_body_cam^T dR R_body_cam.
    const Eigen::Matrix3d cam = R_body_cam.transpose() * (*dR) * R_body_cam;
    const Eigen::Matrix3d truth_cam = (R0 * R_body_cam).transpose() * (R1 * R_body_cam);
    EXPECT_LT(geometry::rotation_angle_rad(cam.transpose() * truth_cam), 1e-3 * kDeg);
  }
  EXPECT_LT(worst, 1e-3 * kDeg);
}

TEST(ImuPrior, GapAndOutOfOrderSamples) {
  GyroBuffer gyro;
  for (std::int64_t t = 0; t <= 100'000'000; t += 5'000'000) gyro.add(t, Eigen::Vector3d(0, 0, 1));
  for (std::int64_t t = 300'000'000; t <= 400'000'000; t += 5'000'000) gyro.add(t, Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(gyro.add(350'000'000, Eigen::Vector3d::Zero()), SampleStatus::kOutOfOrder);
  EXPECT_EQ(gyro.add(500'000'000, Eigen::Vector3d(NAN, 0, 0)), SampleStatus::kNonFinite);
  const auto ok = gyro.rotation_between(10'000'000, 90'000'000, 50'000'000, Eigen::Vector3d::Zero());
  ASSERT_TRUE(ok.has_value());
  EXPECT_NEAR(geometry::rotation_angle_rad(*ok), 0.08, 1e-9);  // 1 rad/s for 80 ms
  EXPECT_FALSE(gyro.rotation_between(50'000'000, 350'000'000, 50'000'000, Eigen::Vector3d::Zero()).has_value());
  EXPECT_FALSE(gyro.rotation_between(400'000'000, 600'000'000, 50'000'000, Eigen::Vector3d::Zero()).has_value());
}

TEST(MetricPositions, InterpolatesAndBoundsExtrapolation) {
  PositionBuffer b;
  b.add(0, {0, 0, 0});
  b.add(100, {1, 2, 3});
  EXPECT_EQ(b.add(50, {0, 0, 0}), SampleStatus::kOutOfOrder);
  EXPECT_LT((*b.at(25, 0) - Eigen::Vector3d(0.25, 0.5, 0.75)).norm(), 1e-12);
  EXPECT_TRUE(b.at(110, 20).has_value());
  EXPECT_FALSE(b.at(200, 20).has_value());
}

TEST(ScaleEstimator, WindowedMeanThenLowPass) {
  ScaleEstimatorOptions o;
  o.window = 3;
  o.lowpass_alpha = 0.5;
  ScaleEstimator s(o, 1.0);
  // VO moves 0.5 units while the vehicle moves 1 m: the true scale is 2 m per unit.
  EXPECT_TRUE(s.add_interval({0.5, 0, 0}, {1.0, 0, 0}));
  EXPECT_NEAR(s.scale(), 1.5, 1e-12);  // 1 + 0.5 (2 - 1)
  EXPECT_TRUE(s.add_interval({0, 0.5, 0}, {0, 1.0, 0}));
  EXPECT_NEAR(s.scale(), 1.75, 1e-12);
  for (int i = 0; i < 30; ++i) s.add_interval({0.5, 0, 0}, {1.0, 0, 0});
  EXPECT_NEAR(s.scale(), 2.0, 1e-6);
  // Hovering (metric travel below min_distance_m): no quotient, the scale holds.
  EXPECT_FALSE(s.add_interval({0.01, 0, 0}, {0.02, 0, 0}));
  EXPECT_NEAR(s.scale(), 2.0, 1e-6);
}

TEST(ScaleEstimator, ChangeUnitReexpressesQuotientsAndScale) {
  ScaleEstimatorOptions o;
  o.window = 3;
  o.lowpass_alpha = 0.5;
  ScaleEstimator s(o, 1.0);
  EXPECT_TRUE(s.add_interval({0.5, 0, 0}, {1.0, 0, 0}));  // quotient 2, scale 1.5
  EXPECT_EQ(s.window_fill(), 1u);
  // The map is multiplied by 1.5 (new unit = 1.5 old units): quotient 2 -> 4/3, scale 1.5 -> 1.
  s.change_unit(1.5);
  EXPECT_NEAR(s.scale(), 1.0, 1e-12);
  EXPECT_EQ(s.window_fill(), 1u);
  // A new quotient in the new unit (1 m over 0.75 units = 4/3) joins the converted one:
  // mean 4/3, scale 1 + 0.5 (4/3 - 1) = 7/6.
  EXPECT_TRUE(s.add_interval({0.75, 0, 0}, {1.0, 0, 0}));
  EXPECT_NEAR(s.scale(), 7.0 / 6.0, 1e-12);
  s.change_unit(0.0);  // not a unit: ignored
  s.change_unit(NAN);
  EXPECT_NEAR(s.scale(), 7.0 / 6.0, 1e-12);
}

}  // namespace
}  // namespace mav::direct_vo
