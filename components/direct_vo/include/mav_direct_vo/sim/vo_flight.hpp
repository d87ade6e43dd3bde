#pragma once
// An offline harness around DirectVo: flies a closed-form path (mav_sensors/path_spec.hpp)
// through a generated forest, renders the front camera at the frame rate, feeds a simulated
// gyro (SimImu) and the true metric body position, and measures what the issue asks for:
// trajectory error relative to the distance flown, the metric scale, the depth maps against the
// renderer's true depth, tracking losses and per-frame time. `mav eval vo` / `mav bench vo`
// (components/tools) sit on top of run_vo_flight() / run_vo_benchmark().
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "mav_direct_vo/direct_vo.hpp"
#include "mav_sensors/path_spec.hpp"
#include "mav_world/forest_options.hpp"
#include "mav_world/pinhole_camera.hpp"

namespace mav::direct_vo::sim {

/// What the VO hands the mapper after a frame: the current keyframe's semi-dense inverse depth
/// and variance (CV_32FC1; NaN where there is no estimate, as DirectVo returns them; the DDS
/// node writes 0 there instead), the undistorted camera, and the keyframe's camera pose
/// (x right, y down, z forward) both as the VO estimates it and as it truly was.
struct VoDepthSample {
  std::int64_t frame_t_ns = 0;
  std::uint64_t keyframe_id = 0;
  bool is_new_keyframe = false;
  cv::Mat inv_depth_per_m, inv_depth_var;
  PinholeIntrinsics camera;
  Eigen::Isometry3d T_world_keyframe_est = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_world_keyframe_true = Eigen::Isometry3d::Identity();
  cv::Mat keyframe_true_depth_m;  ///< the renderer's depth of the keyframe's image
};

struct VoFlightOptions {
  sensors::PathSpec path;  ///< default: straight 1.5 m/s at 1.5 m
  world::ForestOptions forest;
  world::PinholeCamera camera = world::PinholeCamera::front_640x480();
  double frame_rate_hz = 15.0;
  double imu_rate_hz = 200.0;
  std::uint64_t imu_seed = 11;
  /// Gaussian noise on the metric position input, m (0 = truth).
  double metric_position_noise_m = 0.0;
  /// From metric_position_scale_after_s on, the metric input's displacement from where it was
  /// then is multiplied by metric_position_scale (a metric sensor that disagrees with the
  /// bootstrap's unit: what the VO's internal scale drift looks like from the inside).
  double metric_position_scale = 1.0;
  double metric_position_scale_after_s = 0.0;
  /// No metric position before this time, s (the vehicle's state comes over the radio link and
  /// its first samples reach the base station after the VO has taken its first keyframe).
  double metric_position_from_s = 0.0;
  /// Image noise of the renderer, levels.
  double image_noise_sigma = 1.0;
  /// JPEG round trip of every frame at this quality (the video link: config/sensors/sim.yaml
  /// jpeg_quality 80); 0 = raw frames.
  int jpeg_quality = 0;
  /// Depth evaluation: the keyframe depth map in use at each frame against the true depth of
  /// that keyframe's image; frames before eval_after_s are left out (bootstrap).
  double eval_after_s = 1.0;
  /// The "confident" figures keep only pixels whose inverse-depth sigma is at most this
  /// fraction of the inverse depth (the gross errors at trunk silhouettes carry a large sigma:
  /// they lie within the seed's near/far hypotheses).
  double confident_max_rel_sigma = 0.1;
  /// Print one line per frame to stderr (status, errors, stats) for tuning.
  bool trace = false;
  /// Prints, for each keyframe as it was when the VO moved on (what `mav eval vo` scores), the
  /// squared depth error in [1,5] and [5,10] m and its largest gross (> 25 %) pixels.
  bool trace_keyframes = false;
  /// With trace: at frame dump_frame write a PNG (true depth | estimate | ratio) to dump_path.
  int dump_frame = -1;
  std::string dump_path;
  /// Called after every frame once the VO has a keyframe (the mapper's benchmark collects its
  /// inputs this way); the matrices are fresh copies the callee may keep.
  std::function<void(const VoDepthSample&)> on_depth;
  /// Settings of the VO; camera and mount are overwritten from `camera` and the default mount.
  DirectVoOptions vo;
};

struct DepthBin {
  double rmse_m = 0.0, median_rel_error = 0.0;
  std::size_t samples = 0;
  /// Share of samples with a relative error above 25 % (gross errors dominate the RMSE), and
  /// the RMSE without them.
  double gross_fraction = 0.0, rmse_without_gross_m = 0.0;
};

struct VoFlightReport {
  std::size_t frames = 0, tracked = 0, lost = 0, initialising = 0;
  std::uint64_t reinitialisations = 0, keyframes = 0, gyro_gaps = 0, scale_folds = 0;
  double distance_m = 0.0;
  double final_position_error_m = 0.0, max_position_error_m = 0.0;
  double final_rotation_error_deg = 0.0;
  double final_scale = 1.0;
  /// Reported / true camera travel over the last 2 s, minus 1.
  double trajectory_scale_error = 0.0;
  /// Median over evaluated frames of median(estimated / true depth) - 1 (depth map scale).
  double depth_scale_error = 0.0;
  DepthBin bin_1_5, bin_5_10;
  double median_rel_error_10m = 0.0;
  double mean_coverage = 0.0;
  /// The same over the confident pixels only (see confident_max_rel_sigma).
  DepthBin confident_1_5, confident_5_10;
  double confident_median_rel_error_10m = 0.0, confident_coverage = 0.0;
  double median_frame_ms = 0.0, p95_frame_ms = 0.0;
};

VoFlightReport run_vo_flight(const VoFlightOptions& options);

struct VoBenchOptions {
  int frames = 60;
  double frame_rate_hz = 15.0;
  double speed_mps = 1.5;
};

struct VoBenchResolution {
  int width = 0, height = 0;
  double median_ms = 0.0, p95_ms = 0.0, fps_at_median = 0.0;
  /// Medians of the stages (VoFrameResult timings) and of hypotheses(), ms.
  double preprocess_ms = 0.0, tracking_ms = 0.0, mapping_ms = 0.0, regularize_ms = 0.0, hypotheses_ms = 0.0;
};

struct VoBenchResult {
  VoBenchResolution r640, r320;
};

/// Renders a straight forest flight once per resolution (not timed), then times
/// process_frame (tracking + depth update + regularisation) plus hypotheses() per frame on the
/// calling thread, at 640x480 and 320x240.
VoBenchResult run_vo_benchmark(const VoBenchOptions& options);

}  // namespace mav::direct_vo::sim
