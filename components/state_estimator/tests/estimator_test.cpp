// The whole estimator on exact synthetic flights over a textured level plane: known velocity
// from pure translation, zero velocity under pure rotation, coasting through range dropouts and
// textureless ground, a moving patch rejected, malformed inputs rejected and counted.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include "mav_state_estimator/so3.hpp"
#include "mav_state_estimator/state_estimator.hpp"
#include "plane_scene.hpp"

namespace mav::state_estimator {
namespace {

constexpr double kG = 9.81;
constexpr std::int64_t kImuPeriodNs = 5'000'000;  // 200 Hz; frames every 4th (50 Hz), range every 10th (20 Hz)

struct Truth {
  Eigen::Quaterniond q_world_body = Eigen::Quaterniond::Identity();
  Eigen::Vector3d p_world_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_world_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_body_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_world_mps2 = Eigen::Vector3d::Zero();
};

/// What to perturb at time t.
struct Faults {
  std::function<bool(double)> range_dropout = [](double) { return false; };
  std::function<bool(double)> textureless = [](double) { return false; };
  cv::Rect moving_patch;  ///< image region whose texture slides on its own
};

struct FlightRun {
  std::vector<VehicleStateEstimate> imu_states, camera_states;
  std::vector<Truth> truth_at_imu;
  EstimatorCounters counters;
  double max_raw_flow_px = 0.0;
  double min_inlier_fraction = 1.0;  ///< over camera updates: inliers / correspondences
};

/// Ideal sensors (noise-free IMU, exact range) on the truth `motion`, for duration_s.
FlightRun simulate(const std::function<Truth(double)>& motion, double duration_s, const Faults& faults = {}) {
  StateEstimatorOptions options;
  StateEstimator estimator(options);
  const test::PlaneScene scene;
  InitialState init;
  init.q_world_body = motion(0.0).q_world_body;
  init.pos_w_m = motion(0.0).p_world_m;
  estimator.initialize(init);
  FlightRun run;
  const int steps = static_cast<int>(std::round(duration_s * 1e9 / kImuPeriodNs));
  for (int k = 0; k <= steps; ++k) {
    const std::int64_t t_ns = k * kImuPeriodNs;
    const double t = 1e-9 * t_ns;
    const Truth s = motion(t);
    ImuInput imu;
    imu.t_ns = t_ns;
    imu.gyro_radps = s.omega_body_radps;
    imu.accel_mps2 = s.q_world_body.conjugate() * (s.a_world_mps2 + Eigen::Vector3d(0, 0, kG));
    const InputResult r = estimator.on_imu(imu);
    EXPECT_EQ(r.status, InputStatus::kUsed);
    run.imu_states.push_back(*r.state);
    run.truth_at_imu.push_back(s);
    if (k % 10 == 0) {
      const double cos_tilt = (s.q_world_body * Eigen::Vector3d::UnitZ()).z();
      const double range = faults.range_dropout(t) ? std::numeric_limits<double>::quiet_NaN() : s.p_world_m.z() / cos_tilt;
      estimator.on_range({t_ns, range});
    }
    if (k % 4 == 0) {
      Eigen::Isometry3d T_wb = Eigen::Isometry3d::Identity();
      T_wb.linear() = s.q_world_body.toRotationMatrix();
      T_wb.translation() = s.p_world_m;
      const cv::Rect flat = faults.textureless(t) ? cv::Rect(0, 0, 160, 120) : cv::Rect();
      // The patch's texture slides sideways at 0.6 m/s on its own.
      const cv::Mat image = scene.render(options.camera, T_wb * options.camera.T_body_cam, flat, faults.moving_patch,
                                         Eigen::Vector2d(0.0, 0.6 * t));
      const InputResult f = estimator.on_frame({t_ns, image});
      EXPECT_NE(f.status, InputStatus::kRejected) << f.reason;
      if (f.state) {
        run.camera_states.push_back(*f.state);
        EXPECT_EQ(f.state->source, StateSource::kCameraUpdate);
      }
      const FlowFit& fit = estimator.last_frame().fit;
      if (f.state && fit.points > 0) {
        run.min_inlier_fraction = std::min(run.min_inlier_fraction, double(fit.inliers) / double(fit.points));
      }
      const FlowTracks& tr = estimator.last_frame().tracks;
      for (std::size_t i = 0; i < tr.prev_px.size(); ++i) {
        run.max_raw_flow_px = std::max(run.max_raw_flow_px, cv::norm(tr.curr_px[i] - tr.prev_px[i]));
      }
    }
  }
  run.counters = estimator.counters();
  return run;
}

/// Level flight at 1.5 m with constant world velocity and heading.
std::function<Truth(double)> translation(const Eigen::Vector3d& v, double yaw_rad) {
  return [v, yaw_rad](double t) {
    Truth s;
    s.q_world_body = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ());
    s.p_world_m = Eigen::Vector3d(0, 0, 1.5) + v * t;
    s.v_world_mps = v;
    return s;
  };
}

TEST(StateEstimator, PureTranslationGivesTheKnownVelocity) {
  const Eigen::Vector3d v(1.2, -0.6, 0.0);
  const FlightRun run = simulate(translation(v, 0.4), 2.0);
  ASSERT_GT(run.camera_states.size(), 90u);
  EXPECT_GT(run.counters.frame_used, 90u);
  // After the first half second (the velocity starts at zero) every camera update is within
  // 3 cm/s of the truth.
  for (const VehicleStateEstimate& s : run.camera_states) {
    if (s.t_ns < 500'000'000) continue;
    EXPECT_NEAR(s.vel_w_mps.x(), v.x(), 0.03);
    EXPECT_NEAR(s.vel_w_mps.y(), v.y(), 0.03);
    EXPECT_NEAR(s.vel_w_mps.z(), 0.0, 0.05);
    EXPECT_TRUE(s.valid);
    EXPECT_NEAR(s.height_agl_m, 1.5, 0.02);
  }
  // Position over the last second: the known displacement within 2 cm.
  const Eigen::Vector3d d = run.imu_states.back().pos_w_m - run.imu_states[200].pos_w_m;
  EXPECT_NEAR(d.x(), v.x(), 0.02);
  EXPECT_NEAR(d.y(), v.y(), 0.02);
  EXPECT_NEAR(run.imu_states.back().yaw_rad, 0.4, 1e-3);
  // IMU-propagated outputs in between, at the IMU's 200 Hz.
  EXPECT_EQ(run.imu_states.size(), 401u);
  EXPECT_EQ(run.imu_states[5].source, StateSource::kImuPropagated);
}

TEST(StateEstimator, PureRotationGivesNearZeroVelocityAfterGyroCompensation) {
  // Hovering at 1.5 m while rocking about a fixed body axis by +-0.25 rad at 0.7 Hz.
  const Eigen::Vector3d axis = Eigen::Vector3d(0.6, -0.5, 0.62).normalized();
  const double A = 0.25, w = 2.0 * M_PI * 0.7;
  const auto motion = [=](double t) {
    Truth s;
    s.q_world_body = Eigen::Quaterniond(Eigen::AngleAxisd(A * std::sin(w * t), axis));
    s.p_world_m = Eigen::Vector3d(0, 0, 1.5);
    s.omega_body_radps = axis * (A * w * std::cos(w * t));
    return s;
  };
  const FlightRun run = simulate(motion, 3.0);
  EXPECT_GT(run.max_raw_flow_px, 2.5);  // the rotation moves the image as 1.9 m/s would...
  ASSERT_GT(run.camera_states.size(), 140u);
  double max_speed = 0.0;
  for (const VehicleStateEstimate& s : run.camera_states) max_speed = std::max(max_speed, s.vel_w_mps.head<2>().norm());
  EXPECT_LT(max_speed, 0.05);  // ...but none of it is taken for translation
  EXPECT_LT(run.imu_states.back().pos_w_m.head<2>().norm(), 0.03);
}

TEST(StateEstimator, RangeDropoutWidensTheCovarianceWithoutJumping) {
  const Eigen::Vector3d v(1.5, 0.0, 0.0);
  Faults faults;
  faults.range_dropout = [](double t) { return t >= 1.0 && t < 2.0; };
  const FlightRun run = simulate(translation(v, 0.0), 3.0, faults);
  EXPECT_EQ(run.counters.range_dropout, 20u);  // 1 s at 20 Hz
  const auto at = [&](double t) { return run.imu_states[static_cast<std::size_t>(std::lround(t * 200))]; };
  // z coasts on the accelerometer and the flow's vertical rate: its variance grows all
  // through the dropout (sampled at the same phase of the 50 Hz camera cycle)...
  const double var_before = at(0.95).covariance(2, 2);
  for (double t = 1.05; t < 1.9; t += 0.1) EXPECT_GT(at(t + 0.1).covariance(2, 2), at(t).covariance(2, 2)) << t;
  EXPECT_GT(at(1.95).covariance(2, 2), 2.0 * var_before);
  EXPECT_LT(at(2.95).covariance(2, 2), 1.3 * var_before);  // ...and shrinks when ranges return
  EXPECT_GT(at(1.95).covariance(3, 3), at(0.95).covariance(3, 3));  // v scales with the height
  // No jump anywhere: consecutive IMU-rate outputs differ by what 1.5 m/s moves in 5 ms.
  for (std::size_t i = 100; i < run.imu_states.size(); ++i) {
    const Eigen::Vector3d dp = run.imu_states[i].pos_w_m - run.imu_states[i - 1].pos_w_m;
    EXPECT_NEAR(dp.x(), 1.5 * 0.005, 0.002) << i;
    EXPECT_LT(std::abs(dp.z()), 0.002) << i;
    EXPECT_NEAR(run.imu_states[i].vel_w_mps.x(), 1.5, 0.05) << i;
  }
  // The flow still measures through the dropout, on the coasting height.
  EXPECT_GT(run.counters.frame_used, 110u);
}

TEST(StateEstimator, TexturelessGroundCoastsOnTheImuWithAWideningCovariance) {
  const Eigen::Vector3d v(1.0, 0.5, 0.0);
  Faults faults;
  faults.textureless = [](double t) { return t >= 1.0 && t < 1.5; };
  const FlightRun run = simulate(translation(v, 0.0), 2.5, faults);
  EXPECT_GE(run.counters.frame_textureless, 20u);
  const auto at = [&](double t) { return run.imu_states[static_cast<std::size_t>(std::lround(t * 200))]; };
  EXPECT_GT(at(1.49).covariance(3, 3), 3.0 * at(0.99).covariance(3, 3));
  EXPECT_GT(at(1.49).covariance(0, 0), at(0.99).covariance(0, 0));
  for (double t = 1.0; t < 1.5; t += 0.05) EXPECT_NEAR(at(t).vel_w_mps.x(), 1.0, 0.03) << t;  // coasting, no jump
  EXPECT_NEAR(at(2.4).vel_w_mps.x(), 1.0, 0.03);
  EXPECT_LT(at(2.4).covariance(3, 3), 2.0 * at(0.99).covariance(3, 3));
}

TEST(StateEstimator, AnIndependentlyMovingPatchIsRejected) {
  const Eigen::Vector3d v(1.0, 0.0, 0.0);
  Faults faults;
  faults.moving_patch = cv::Rect(0, 0, 50, 120);  // left third of the image slides at 0.6 m/s
  const FlightRun run = simulate(translation(v, 0.0), 2.0, faults);
  // Left unrejected, a third of the points at +0.6 m/s would bias vy by ~0.2 m/s.
  EXPECT_LT(run.min_inlier_fraction, 0.8);
  for (const VehicleStateEstimate& s : run.camera_states) {
    if (s.t_ns < 500'000'000) continue;
    EXPECT_NEAR(s.vel_w_mps.x(), 1.0, 0.06);
    EXPECT_NEAR(s.vel_w_mps.y(), 0.0, 0.06);
  }
}

TEST(StateEstimator, MalformedInputsAreRejectedWithAReasonAndCounted) {
  StateEstimator est(StateEstimatorOptions{});
  ASSERT_EQ(est.on_imu({1'000'000'000, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, kG)}).status,
            InputStatus::kUsed);
  const VehicleStateEstimate before = est.state();
  const double nan = std::numeric_limits<double>::quiet_NaN();

  InputResult r = est.on_imu({1'005'000'000, Eigen::Vector3d(nan, 0, 0), Eigen::Vector3d(0, 0, kG)});
  EXPECT_EQ(r.status, InputStatus::kRejected);
  EXPECT_NE(std::string(r.reason), "");
  r = est.on_imu({1'000'000'000, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, kG)});  // same stamp
  EXPECT_EQ(r.status, InputStatus::kRejected);
  r = est.on_imu({990'000'000, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, kG)});  // earlier
  EXPECT_EQ(r.status, InputStatus::kRejected);
  EXPECT_EQ(est.counters().imu_rejected_nonfinite, 1u);
  EXPECT_EQ(est.counters().imu_rejected_out_of_order, 2u);

  EXPECT_EQ(est.on_frame({1'000'000'000, cv::Mat(100, 160, CV_8UC1, cv::Scalar(0))}).status, InputStatus::kRejected);
  EXPECT_EQ(est.on_frame({1'000'000'000, cv::Mat(120, 160, CV_8UC3, cv::Scalar(0))}).status, InputStatus::kRejected);
  EXPECT_EQ(est.on_frame({1'000'000'000, cv::Mat()}).status, InputStatus::kRejected);
  EXPECT_EQ(est.counters().frame_rejected_wrong_size, 3u);
  const cv::Mat ok(120, 160, CV_8UC1, cv::Scalar(100));
  EXPECT_EQ(est.on_frame({1'000'000'000, ok}).status, InputStatus::kIgnored);  // first frame
  EXPECT_EQ(est.on_frame({1'000'000'000, ok}).status, InputStatus::kRejected);  // not after the last
  EXPECT_EQ(est.counters().frame_rejected_out_of_order, 1u);
  EXPECT_EQ(est.on_frame({1'500'000'000, ok}).status, InputStatus::kRejected);  // IMU clock far behind
  EXPECT_EQ(est.counters().frame_rejected_stale, 1u);

  EXPECT_EQ(est.on_range({1'000'000'000, 1.5}).status, InputStatus::kUsed);
  EXPECT_EQ(est.on_range({1'000'000'000, 1.5}).status, InputStatus::kRejected);
  EXPECT_EQ(est.on_range({1'001'000'000, -2.0}).status, InputStatus::kRejected);
  EXPECT_EQ(est.on_range({800'000'000, 1.5}).status, InputStatus::kRejected);
  EXPECT_EQ(est.on_range({1'002'000'000, nan}).status, InputStatus::kIgnored);
  EXPECT_EQ(est.on_range({1'003'000'000, -std::numeric_limits<double>::infinity()}).status, InputStatus::kIgnored);
  EXPECT_EQ(est.on_range({1'004'000'000, std::numeric_limits<double>::infinity()}).status, InputStatus::kIgnored);
  const EstimatorCounters& c = est.counters();
  EXPECT_EQ(c.range_rejected_out_of_order, 2u);
  EXPECT_EQ(c.range_rejected_nonfinite, 1u);
  EXPECT_EQ(c.range_dropout, 1u);
  EXPECT_EQ(c.range_too_close, 1u);
  EXPECT_EQ(c.range_no_return, 1u);
  EXPECT_EQ(c.rejected_total(), 3u + 5u + 3u);
  // Nothing rejected changed the state (the one used range set z).
  const VehicleStateEstimate after = est.state();
  EXPECT_EQ(after.pos_w_m.head<2>(), before.pos_w_m.head<2>());
  EXPECT_EQ(after.vel_w_mps, before.vel_w_mps);
  EXPECT_DOUBLE_EQ(after.pos_w_m.z(), 1.5);
  EXPECT_TRUE(after.valid);
  EXPECT_FALSE(before.valid);  // no height before the first range
}

}  // namespace
}  // namespace mav::state_estimator

namespace mav::state_estimator {
namespace {

TEST(StateEstimator, AnImuGapIsBridgedWithoutRotationOrAcceleration) {
  // 1 s of level hover at 200 Hz, a 1.2 s gap (the sensors restarted), then a sample with a yaw
  // rate of 0.05 rad/s: holding that rate over the gap would turn the heading by 3.4 deg.
  StateEstimator est(StateEstimatorOptions{});
  std::int64_t t = 1'000'000'000;
  for (int i = 0; i < 200; ++i, t += 5'000'000) {
    ASSERT_EQ(est.on_imu({t, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, kG)}).status, InputStatus::kUsed);
  }
  const double yaw_before = est.state().yaw_rad;
  const Eigen::Vector3d vel_before = est.state().vel_w_mps;
  t += 1'200'000'000;
  ASSERT_EQ(est.on_imu({t, Eigen::Vector3d(0, 0, 0.05), Eigen::Vector3d(0.5, 0, kG)}).status, InputStatus::kUsed);
  EXPECT_EQ(est.counters().imu_gaps, 1u);
  EXPECT_NEAR(est.state().yaw_rad, yaw_before, 1e-9);
  EXPECT_NEAR((est.state().vel_w_mps - vel_before).norm(), 0.0, 1e-9);  // no 0.5 m/s^2 x 1.2 s
  // The next sample, 5 ms on, integrates normally again.
  t += 5'000'000;
  est.on_imu({t, Eigen::Vector3d(0, 0, 0.05), Eigen::Vector3d(0, 0, kG)});
  EXPECT_NEAR(est.state().yaw_rad - yaw_before, 0.05 * 0.005, 1e-6);
}

}  // namespace
}  // namespace mav::state_estimator
