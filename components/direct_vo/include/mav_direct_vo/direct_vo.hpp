#pragma once
// The seed's perception pipeline (Sec. IV) as one class a test drives with images, gyro rates
// and the vehicle's metric position; no DDS.
//
// Per frame (process_frame):
//   1. checks: CV_8UC1, the configured size, a stamp after the previous frame; else rejected
//      with a reason and counted, nothing changes;
//   2. undistortion (radial-tangential, maps computed once) and an image pyramid;
//   3. initial guess of T_frame_kf: constant velocity, with the rotation replaced by the gyro
//      preintegrated between the two frames (seed Eq. 4-6), R_cam_prev_cam_cur =
//      R_body_cam^T Delta R R_body_cam, when `use_imu_prior` and the gyro covers the interval
//      (a gap: constant velocity, counted); optionally the same rotation also enters the
//      alignment as a Gaussian prior (imu_rotation_prior_sigma_rad > 0; default 0 = the seed);
//   4. direct tracking against the keyframe (Eq. 1, DirectTracker), lost when < 4 % usable;
//   5. mapping: the frame observes the keyframe's semi-dense inverse-depth map (epipolar
//      stereo + fusion, components/semidense), then regularisation; a new keyframe when the
//      camera moved more than keyframe_distance_fraction of the mean scene depth or the
//      overlap fell below keyframe_min_usable_fraction: the depth is propagated into it;
//   6. metric scale (seed "Scale Estimation"): quotients of metric / VO distance over
//      intervals of scale_interval_frames frames, windowed mean, low-pass (ScaleEstimator);
//      reported poses integrate the VO's frame-to-frame motion with its translation times the
//      scale, depths are VO depths times the scale.
//
// Monocular bootstrap (our choice, for a vehicle that knows its own motion): a new keyframe
// (first frame, or after tracking was lost for lost_frames_before_reinit frames) starts with no
// depth; until its coverage reaches init_min_coverage, each frame's pose relative to it comes
// from the priors alone (gyro rotation + metric displacement of the camera) and only feeds the
// depth map. The VO's internal unit is therefore the metre from the start (scale ~1), and a
// stationary vehicle (no baseline) adds no depth and reports no motion. The initial attitude
// is the vehicle's attitude (add_attitude) at every (re)initialisation, initial_R_world_body
// without one (identity = level, heading +x).
#include <cstdint>
#include <memory>
#include <string>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "mav_config/config.hpp"
#include "mav_direct_vo/camera.hpp"
#include "mav_direct_vo/direct_tracker.hpp"
#include "mav_direct_vo/scale_estimator.hpp"
#include "mav_direct_vo/undistorter.hpp"
#include "mav_semidense/depth_hypotheses.hpp"
#include "mav_semidense/depth_map_options.hpp"

namespace mav::direct_vo {

struct DirectVoOptions {
  /// The raw camera and its distortion (identity when all zero).
  PinholeIntrinsics camera;
  RadTanDistortion distortion;
  /// Camera mount: p_body = T_body_cam p_cam (default: the sim's front camera, level, 8 cm ahead).
  Eigen::Isometry3d T_body_cam = default_T_body_cam();
  /// Attitude of the body at the first frame in the metric world frame.
  Eigen::Matrix3d initial_R_world_body = Eigen::Matrix3d::Identity();

  TrackerOptions tracker;
  semidense::DepthMapOptions depth;
  ScaleEstimatorOptions scale;
  /// Quotient every 3 frames (0.2 s at 15 Hz), mean of 3, alpha 0.5: on the 640x480 forest
  /// flight this follows the VO's scale drift (~0.6 %/s) with ~0.2 % lag; the slower 5/5/0.3
  /// lagged by ~1.6 % (trajectory error 1.3 % instead of 0.9 % of the distance).
  int scale_interval_frames = 3;
  /// Beyond the seed (which only multiplies the outputs by the scale): at every new keyframe,
  /// once the scale window is full, the map is multiplied by the current scale (rescale) and
  /// the scale re-expressed in the new unit, so the VO's internal unit stays the metre.
  /// Without it the internal unit follows monocular scale drift without bound (closed-loop
  /// seed-103 flight: 1 m = 1.7 units after 27 s, 4 units after 95 s), and every option in map
  /// units (depth.min/max_depth_m, depth.max_inv_depth_sigma, init_*_baseline_m) drifts with
  /// it: far trees leave the depth range, coverage fell from 26 % to 4 % and tracking was lost.
  bool fold_scale_into_map = true;

  /// Rotation prior from the gyro (seed Sec. IV-B); false: constant velocity only.
  bool use_imu_prior = true;
  /// Beyond the seed: also keep the tracked rotation near the gyro's (RotationPrior) with this
  /// standard deviation per frame interval, rad; 0 = the seed's use (initial guess only).
  /// Measured (direct_vo_flight_probe, rendered forest): at 640x480 the seed's use is as good
  /// or better (straight 10 s: 0.84 % vs 1.16 % of the distance; rotate 120 deg/s: 0 losses
  /// both), the prior then drifting with the gyro bias; at 320x240 1e-4 helps a lot (rotate:
  /// 8 losses -> 0; straight: rotation drift ~1 deg/s -> gyro-like ~0.2 deg/s). Closed loop
  /// at 640x480 with the JPEG link (replay of the seed-103 high-density flight's VO inputs) the
  /// seed's use drifts ~1 deg/s in pitch and loses tracking; config/direct_vo/direct_vo.yaml
  /// sets 3e-4 (with fold_scale_into_map: 541 lost frames of 2455 -> 14).
  double imu_rotation_prior_sigma_rad = 0.0;
  /// Longest hole in the gyro data the prior bridges, s.
  double max_gyro_gap_s = 0.05;
  Eigen::Vector3d gyro_bias_radps = Eigen::Vector3d::Zero();
  /// Metric positions are interpolated; at most this far beyond the newest/oldest, s.
  double max_position_extrapolation_s = 0.1;

  /// New keyframe when |t_frame_kf| > this x mean depth, or usable fraction below the other.
  double keyframe_distance_fraction = 0.12;
  double keyframe_min_usable_fraction = 0.5;
  /// Bootstrap: coverage of the keyframe depth map at which tracking starts, and the smallest
  /// camera displacement that is worth an observation, m.
  double init_min_coverage = 0.02;
  double init_min_baseline_m = 0.03;
  /// A bootstrap keyframe that has not reached init_min_coverage when the camera has moved this
  /// far (m) or turned this much (rad) from it, or after this many frames, is started again from
  /// the current frame (counted in bootstrap_restarts).
  double init_max_baseline_m = 1.0;
  double init_max_rotation_rad = 0.35;
  int init_max_frames = 30;
  /// Consecutive lost frames after which the map is re-initialised from the current frame.
  int lost_frames_before_reinit = 2;
  /// Frames are observed into the depth map only when the camera moved at least this
  /// fraction of the mean depth from the keyframe (a stationary camera invents nothing).
  double min_observe_baseline_fraction = 0.002;
  /// Output rule (LSD-style validity counter): the reported depth (keyframe_depth_m,
  /// keyframe_inv_depth_*, hypotheses) holds only pixels whose validity counter is at least
  /// this. A hypothesis starts at depth.validity_initial from ONE stereo match with no
  /// independent check; a wrong first match (repetitive bark texture: a far depth on a near
  /// trunk) looks exactly like a right one until a second frame confirms or contradicts it.
  /// validity_initial + 1 reports confirmed (fused at least once, or propagated from confirmed)
  /// hypotheses only. The map itself and the tracking keep every hypothesis. 0: report all.
  int report_min_validity = 6;
  /// Output rule: pixels whose relative depth standard deviation sigma_d / d (= sigma_z / z to
  /// first order) exceeds this are not reported. 0: no cap.
  double report_max_rel_sigma = 0.3;

  static Eigen::Isometry3d default_T_body_cam();
  /// Throws config::ConfigError naming the key ("direct_vo::DirectVoOptions: key ...").
  void validate() const;
  /// Keys: camera {fx, fy, cx, cy, width, height}, distortion [k1, k2, p1, p2],
  /// T_body_cam {xyz_m, rpy_deg}, initial_rpy_deg, tracker {...}, depth {...},
  /// scale {window, lowpass_alpha, min_distance_m, max_ratio}, and the scalar fields by name.
  static DirectVoOptions from_config(const config::Node& node);
};

enum class VoStatus { kInitialising, kTracking, kLost, kRejected };
const char* vo_status_name(VoStatus s);

enum class FrameRejection { kNone, kEmpty, kWrongType, kWrongSize, kOutOfOrder };
const char* frame_rejection_name(FrameRejection r);

struct VoFrameResult {
  std::int64_t t_ns = 0;
  VoStatus status = VoStatus::kRejected;
  FrameRejection rejection = FrameRejection::kNone;
  /// Metric pose of the camera (x right, y down, z forward) in the metric world frame.
  Eigen::Isometry3d T_world_cam = Eigen::Isometry3d::Identity();
  double scale = 1.0;  ///< metres per VO unit
  std::uint64_t keyframe_id = 0;
  bool is_new_keyframe = false;
  bool imu_prior_used = false;
  TrackResult tracking;  ///< when the frame was tracked (status kTracking or kLost)
  double usable_fraction = 0.0;
  double residual_rms = 0.0;
  double depth_coverage = 0.0;  ///< valid fraction of the keyframe depth map after the frame
  /// Wall time of the stages on the calling thread, ms (for benchmarks; never asserted):
  /// undistortion + pyramid, tracking (reference + alignment), mapping (observe or
  /// propagate) and regularisation.
  double preprocess_ms = 0.0, tracking_ms = 0.0, mapping_ms = 0.0, regularize_ms = 0.0;
};

struct VoCounters {
  std::uint64_t frames_processed = 0;
  std::uint64_t rejected_empty = 0, rejected_type = 0, rejected_size = 0, rejected_out_of_order = 0;
  std::uint64_t tracking_losses = 0;     ///< frames reported lost
  std::uint64_t reinitialisations = 0;   ///< maps restarted after a loss
  std::uint64_t bootstrap_restarts = 0;  ///< bootstrap keyframes given up for a fresh one
  std::uint64_t keyframes = 0;
  std::uint64_t scale_folds = 0;         ///< metric scale folded into the map (fold_scale_into_map)
  std::uint64_t gyro_gaps = 0;           ///< frames whose interval the gyro did not cover
  std::uint64_t gyro_rejected = 0, positions_rejected = 0, attitudes_rejected = 0;
  std::uint64_t attitude_anchors = 0;    ///< (re)initialisations anchored to the vehicle's attitude
  std::uint64_t rejected_total() const { return rejected_empty + rejected_type + rejected_size + rejected_out_of_order; }
};

class DirectVo {
 public:
  /// Throws config::ConfigError for invalid options.
  explicit DirectVo(const DirectVoOptions& options);
  ~DirectVo();
  DirectVo(DirectVo&&) noexcept;
  DirectVo& operator=(DirectVo&&) noexcept;

  /// Gyro sample, body frame. Non-finite or not after the previous sample: refused (false).
  bool add_gyro(std::int64_t t_ns, const Eigen::Vector3d& omega_b_radps);
  /// The vehicle's own metric position of the body (state estimator / range-based), world frame.
  bool add_metric_position(std::int64_t t_ns, const Eigen::Vector3d& pos_w_m);
  /// The vehicle's own gravity-referenced attitude of the body (the state estimator's), world
  /// frame. Every (re)initialisation anchors the VO's rotation to it: the VO's own absolute
  /// attitude drifts with the gyro bias (~0.1-0.15 deg/s; 22 deg of pitch after 140 s in a
  /// closed-loop replay), and a bootstrap that expresses the metric displacement in a keyframe
  /// rotated that far builds a wrong map, loses it, and starts again, for seconds. Non-finite
  /// or not after the previous sample: refused (false).
  bool add_attitude(std::int64_t t_ns, const Eigen::Quaterniond& q_world_body);
  /// One camera frame (raw, distorted), CV_8UC1 of the configured size.
  VoFrameResult process_frame(std::int64_t t_ns, const cv::Mat& image_u8);

  /// Current keyframe: inverse depth (1/m) and its variance (1/m^2), CV_32FC1, NaN = none;
  /// depth (m); metric pose; and the seed's three hypotheses (mean, near, far) in metres.
  cv::Mat keyframe_inv_depth_per_m() const;
  cv::Mat keyframe_inv_depth_var() const;
  cv::Mat keyframe_depth_m() const;
  semidense::DepthHypotheses hypotheses() const;
  Eigen::Isometry3d T_world_keyframe() const;
  std::uint64_t keyframe_id() const;
  bool has_keyframe() const;

  double scale() const;
  const VoCounters& counters() const;
  const DirectVoOptions& options() const;
  /// The undistorted pinhole camera the depth maps refer to.
  const PinholeIntrinsics& camera() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mav::direct_vo
