// DirectVo end to end on rendered frames (320x240 to stay fast): a 1.5 m/s forward flight with
// the metric-position input, a stationary camera, and bad input.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "mav_direct_vo/sim/vo_flight.hpp"
#include "mav_world/camera_renderer.hpp"
#include "mav_world/forest.hpp"

namespace mav::direct_vo {
namespace {

world::PinholeCamera small_camera() { return {320, 240, 200.0, 200.0, 159.5, 119.5}; }

TEST(DirectVoPipeline, ForwardFlightTrajectoryScaleAndDepthBounded) {
  sim::VoFlightOptions o;
  o.path = sensors::PathSpec::parse("straight:speed=1.5,duration=4");
  o.camera = small_camera();
  // At 320x240 (tracked on 160x120) the gyro rotation prior inside the alignment is what keeps
  // the rotation from drifting ~1 deg/s (see DirectVoOptions::imu_rotation_prior_sigma_rad).
  o.vo.imu_rotation_prior_sigma_rad = 1e-4;
  const sim::VoFlightReport r = sim::run_vo_flight(o);
  EXPECT_EQ(r.frames, 61u);
  EXPECT_EQ(r.lost, 0u);
  EXPECT_GT(r.tracked, 50u);
  EXPECT_NEAR(r.distance_m, 6.0, 0.01);
  EXPECT_LT(r.final_position_error_m, 0.05 * r.distance_m);
  EXPECT_LT(std::abs(r.trajectory_scale_error), 0.1);
  EXPECT_LT(std::abs(r.depth_scale_error), 0.1);
  EXPECT_GT(r.mean_coverage, 0.03);
  EXPECT_GT(r.bin_1_5.samples, 100u);
  EXPECT_LT(r.median_rel_error_10m, 0.15);
  EXPECT_GE(r.keyframes, 2u);
}

// Regression (the gross depth outliers at trunk silhouettes): far depths on near trunks come
// from single, unconfirmed stereo matches and from hypotheses whose relative sigma exceeds 30 %;
// the output rules (report_min_validity, report_max_rel_sigma) keep them out of the reported
// depth at a small coverage cost.
// fold_scale_into_map: from 1.5 s on the metric input reports 1.25 times the true displacement,
// so the bootstrap's unit (true metres) is off by 1.25 from the metric one, as after monocular
// scale drift. Folding makes the map's unit the metric one again: the scale estimate returns to
// ~1 while the reported depths follow the metric input (1.25 x true, the known answer); without
// folding the estimate holds the whole mismatch (1.25) and the map keeps the old unit.
TEST(DirectVoPipeline, MetricScaleIsFoldedIntoTheMap) {
  sim::VoFlightOptions o;
  o.path = sensors::PathSpec::parse("straight:speed=1.5,duration=4");
  o.metric_position_scale = 1.25;
  o.metric_position_scale_after_s = 1.5;
  o.eval_after_s = 3.0;
  const sim::VoFlightReport folded = sim::run_vo_flight(o);
  o.vo.fold_scale_into_map = false;
  const sim::VoFlightReport held = sim::run_vo_flight(o);
  EXPECT_EQ(folded.lost, 0u);
  EXPECT_GE(folded.scale_folds, 2u);
  EXPECT_NEAR(folded.final_scale, 1.0, 0.06);
  EXPECT_NEAR(folded.depth_scale_error, 0.25, 0.08);
  EXPECT_EQ(held.scale_folds, 0u);
  EXPECT_NEAR(held.final_scale, 1.25, 0.08);
  EXPECT_NEAR(held.depth_scale_error, 0.25, 0.08);
}

TEST(DirectVoPipeline, OutputRulesRemoveGrossOutliersAtSmallCoverageCost) {
  sim::VoFlightOptions o;
  o.path = sensors::PathSpec::parse("straight:speed=1.5,duration=4");
  o.camera = small_camera();
  o.vo.imu_rotation_prior_sigma_rad = 1e-4;
  const sim::VoFlightReport ruled = sim::run_vo_flight(o);
  o.vo.report_min_validity = 0;
  o.vo.report_max_rel_sigma = 0.0;
  const sim::VoFlightReport all = sim::run_vo_flight(o);
  std::printf("  gross share [1,5] m: all %.4f, ruled %.4f; [5,10] m: all %.4f, ruled %.4f; coverage %.3f -> %.3f\n",
              all.bin_1_5.gross_fraction, ruled.bin_1_5.gross_fraction, all.bin_5_10.gross_fraction,
              ruled.bin_5_10.gross_fraction, all.mean_coverage, ruled.mean_coverage);
  EXPECT_LT(ruled.bin_1_5.gross_fraction, 0.5 * all.bin_1_5.gross_fraction);
  EXPECT_LT(ruled.bin_5_10.gross_fraction, all.bin_5_10.gross_fraction);
  EXPECT_LT(ruled.mean_coverage, all.mean_coverage);
  // Scored every frame here, fresh keyframes included (few confirmed pixels yet): ~0.68 at 320x240.
  EXPECT_GT(ruled.mean_coverage, 0.6 * all.mean_coverage);
}

// Regression (link_outage_flight_test, stuck at the start): the vehicle's state reaches the base
// station over the radio link after the VO took its first keyframe. The bootstrap took the
// keyframe's metric position from the first state that came (0.3 s and 0.45 m later), so the
// baseline it triangulated with was 0.45 m short and every depth came out a few times too near:
// ground at 2 m read 0.7 m, phantom obstacles just ahead stopped the vehicle, and hovering gave
// the VO nothing to correct them with. A keyframe without a metric position of its own is now
// replaced by one taken when positions come.
TEST(DirectVoPipeline, KeyframeWithoutMetricPositionIsNotTriangulatedAgainstALaterOne) {
  sim::VoFlightOptions o;
  o.path = sensors::PathSpec::parse("straight:speed=1.5,duration=3");
  o.camera = small_camera();
  o.vo.imu_rotation_prior_sigma_rad = 1e-4;
  o.metric_position_from_s = 0.3;
  o.eval_after_s = 0.0;  // the first depth maps are the ones that were wrong
  const sim::VoFlightReport r = sim::run_vo_flight(o);
  EXPECT_EQ(r.lost, 0u);
  EXPECT_GT(r.tracked, 25u);
  EXPECT_LT(std::abs(r.depth_scale_error), 0.1);
  EXPECT_LT(r.median_rel_error_10m, 0.15);
}

TEST(DirectVoPipeline, StationaryCameraInventsNoDepthAndDoesNotDrift) {
  sim::VoFlightOptions o;
  o.path = sensors::PathSpec::parse("straight:speed=0,duration=2");
  o.camera = small_camera();
  const sim::VoFlightReport r = sim::run_vo_flight(o);
  EXPECT_EQ(r.lost, 0u);
  EXPECT_EQ(r.tracked, 0u);                      // no baseline: stays initialising, nothing to track against
  EXPECT_EQ(r.mean_coverage, 0.0);
  EXPECT_LT(r.max_position_error_m, 1e-3);
}

TEST(DirectVoPipeline, RejectsBadFramesWithReasonAndCounts) {
  DirectVoOptions opt;
  opt.camera = {200.0, 200.0, 159.5, 119.5, 320, 240};
  DirectVo vo(opt);
  const cv::Mat good(240, 320, CV_8UC1, cv::Scalar(100));
  EXPECT_EQ(vo.process_frame(1000, good).status, VoStatus::kInitialising);
  VoFrameResult r = vo.process_frame(500, good);
  EXPECT_EQ(r.status, VoStatus::kRejected);
  EXPECT_EQ(r.rejection, FrameRejection::kOutOfOrder);
  r = vo.process_frame(1000, good);
  EXPECT_EQ(r.rejection, FrameRejection::kOutOfOrder);
  r = vo.process_frame(2000, cv::Mat(480, 640, CV_8UC1, cv::Scalar(0)));
  EXPECT_EQ(r.rejection, FrameRejection::kWrongSize);
  r = vo.process_frame(2000, cv::Mat(240, 320, CV_32FC1, cv::Scalar(0)));
  EXPECT_EQ(r.rejection, FrameRejection::kWrongType);
  r = vo.process_frame(2000, cv::Mat());
  EXPECT_EQ(r.rejection, FrameRejection::kEmpty);
  EXPECT_EQ(vo.counters().rejected_total(), 5u);
  EXPECT_EQ(vo.counters().frames_processed, 1u);
  EXPECT_FALSE(vo.add_gyro(10, Eigen::Vector3d(NAN, 0, 0)));
  EXPECT_FALSE(vo.add_metric_position(10, Eigen::Vector3d(0, NAN, 0)));
  // A later good frame is still accepted.
  EXPECT_NE(vo.process_frame(2000, good).status, VoStatus::kRejected);
}

// The vehicle's attitude anchors every (re)initialisation: a VO told it starts 10 deg pitched
// (initial_rpy_deg, as a drifted one would be) but given the vehicle's level attitude makes its
// keyframe level; without the attitude it keeps the wrong start. Known answer: the keyframe's
// camera rotation is the attitude times the mount's, to rounding.
TEST(DirectVoPipeline, InitialisationIsAnchoredToTheVehiclesAttitude) {
  DirectVoOptions opt;
  opt.camera = {200.0, 200.0, 159.5, 119.5, 320, 240};
  opt.initial_R_world_body = Eigen::AngleAxisd(10.0 * M_PI / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const cv::Mat image(240, 320, CV_8UC1, cv::Scalar(100));
  const Eigen::Matrix3d R_body_cam = opt.T_body_cam.linear();
  const Eigen::Quaterniond yawed(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));

  DirectVo anchored(opt);
  EXPECT_TRUE(anchored.add_attitude(0, yawed));
  EXPECT_TRUE(anchored.add_attitude(10'000'000, yawed));
  EXPECT_FALSE(anchored.add_attitude(5'000'000, yawed));  // not after the previous one
  EXPECT_FALSE(anchored.add_attitude(20'000'000, Eigen::Quaterniond(NAN, 0, 0, 0)));
  anchored.process_frame(10'000'000, image);
  EXPECT_LT((anchored.T_world_keyframe().linear() - yawed.toRotationMatrix() * R_body_cam).norm(), 1e-9);
  EXPECT_EQ(anchored.counters().attitude_anchors, 1u);
  EXPECT_EQ(anchored.counters().attitudes_rejected, 2u);

  DirectVo unanchored(opt);
  unanchored.process_frame(10'000'000, image);
  EXPECT_LT((unanchored.T_world_keyframe().linear() - opt.initial_R_world_body * R_body_cam).norm(), 1e-9);
  EXPECT_EQ(unanchored.counters().attitude_anchors, 0u);
}

/// A straight 1.5 m/s flight fed frame by frame, with a hole in the gyro data and two frames
/// that look elsewhere (the camera "blinded"): the VO counts the gap, loses tracking,
/// re-initialises from the metric prior and tracks again; the pose stays near the truth.
TEST(DirectVoPipeline, GyroGapLossAndRecovery) {
  const world::Forest forest = world::generate_forest(world::ForestOptions{});
  const world::PinholeCamera cam = small_camera();
  world::CameraRenderer renderer(forest, cam);
  DirectVoOptions opt;
  opt.camera = {cam.fx_px, cam.fy_px, cam.cx_px, cam.cy_px, cam.width_px, cam.height_px};
  opt.imu_rotation_prior_sigma_rad = 1e-4;  // recommended at 320x240
  DirectVo vo(opt);
  const double fps = 15.0;
  std::vector<VoStatus> status;
  std::int64_t last_gyro = -1;
  for (int i = 0; i < 60; ++i) {
    const double t = i / fps;
    const std::int64_t t_ns = static_cast<std::int64_t>(std::llround(t * 1e9));
    // Gyro at 200 Hz (straight flight: zero rate), missing between 1.0 s and 1.4 s.
    for (std::int64_t g = last_gyro + 5'000'000; g <= t_ns; g += 5'000'000) {
      if (g < 1'000'000'000 || g > 1'400'000'000) {
        vo.add_gyro(g, Eigen::Vector3d::Zero());
      }
      last_gyro = g;
    }
    const Eigen::Vector3d p(1.5 * t, 0.0, 1.5);
    vo.add_metric_position(t_ns, p);
    const bool blind = i == 40 || i == 41;  // looking back: nothing of the keyframe is seen
    const Eigen::Isometry3d T_wc = world::T_world_cam_forward(p + Eigen::Vector3d(0.08, 0, 0.02), blind ? 3.1 : 0.0);
    const VoFrameResult r = vo.process_frame(t_ns, renderer.render(T_wc).image_u8);
    status.push_back(r.status);
    if (!blind && i > 45) {
      EXPECT_LT((r.T_world_cam.translation() - T_wc.translation()).norm(), 0.3) << i;
    }
  }
  EXPECT_GE(vo.counters().gyro_gaps, 5u);   // frames 15..21 have no gyro cover
  EXPECT_GE(vo.counters().tracking_losses, 1u);
  EXPECT_GE(vo.counters().reinitialisations, 1u);
  EXPECT_EQ(status[41], VoStatus::kLost);
  EXPECT_EQ(status.back(), VoStatus::kTracking);
  EXPECT_EQ(status[30], VoStatus::kTracking);  // the gyro gap alone did not lose tracking
}

TEST(DirectVoOptions, RejectsBadValuesNamingTheKey) {
  DirectVoOptions o;
  o.keyframe_distance_fraction = -1.0;
  try {
    o.validate();
    FAIL() << "accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(e.key(), "keyframe_distance_fraction");
  }
  const config::Node n = config::Node::from_string("use_imu_prior: false\nscale: {window: 7}\n", "test.yaml");
  const DirectVoOptions p = DirectVoOptions::from_config(n);
  EXPECT_FALSE(p.use_imu_prior);
  EXPECT_EQ(p.scale.window, 7);
  EXPECT_THROW(DirectVoOptions::from_config(config::Node::from_string("bogus: 1\n", "t.yaml")), config::ConfigError);
}

}  // namespace
}  // namespace mav::direct_vo
