#include "mav_direct_vo/direct_vo.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "mav_direct_vo/image_pyramid.hpp"
#include "mav_geometry/pose_history.hpp"
#include "mav_direct_vo/sample_buffers.hpp"
#include "mav_direct_vo/tracking_reference.hpp"
#include "mav_semidense/keyframe_depth_map.hpp"

namespace mav::direct_vo {

namespace {

semidense::Intrinsics to_semidense(const PinholeIntrinsics& k) {
  semidense::Intrinsics s;
  s.fx = k.fx;
  s.fy = k.fy;
  s.cx = k.cx;
  s.cy = k.cy;
  s.width = k.width;
  s.height = k.height;
  return s;
}

std::int64_t seconds_to_ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

}  // namespace

struct DirectVo::Impl {
  explicit Impl(const DirectVoOptions& o)
      : opt(o),
        undistorter(o.camera, o.distortion),
        tracker(o.tracker),
        depth(to_semidense(o.camera), o.depth),
        scale(o.scale, 1.0) {
    R_body_cam = o.T_body_cam.linear();
  }

  DirectVoOptions opt;
  Undistorter undistorter;
  DirectTracker tracker;
  semidense::KeyframeDepthMap depth;
  ScaleEstimator scale;
  GyroBuffer gyro;
  PositionBuffer positions;
  geometry::PoseHistory attitudes{1024};  ///< the vehicle's attitude (rotation only), ~5 s at 200 Hz
  VoCounters counters;
  Eigen::Matrix3d R_body_cam;

  // Frame state.
  cv::Mat undistorted;
  ImagePyramid pyramid, kf_pyramid;
  TrackingReference reference;
  bool have_frame = false;
  std::int64_t last_t_ns = 0;
  bool bootstrapping = true;
  int bootstrap_frames = 0;  ///< frames observed into the current bootstrap keyframe
  int consecutive_lost = 0;
  std::uint64_t kf_id = 0;

  // Poses. Internal (VO units): current frame and previous frame relative to the keyframe and
  // the last frame-to-frame motion T_cur_last. Metric: the reported camera pose and the
  // keyframe's pose.
  Eigen::Isometry3d T_cur_kf = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_cur_last = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_world_cam = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_world_kf = Eigen::Isometry3d::Identity();
  // Bootstrap: the keyframe's camera position and rotation prior accumulated since it.
  Eigen::Vector3d kf_cam_pos_w = Eigen::Vector3d::Zero();
  bool kf_has_metric = false;
  std::int64_t kf_t_ns = 0;  ///< stamp of the keyframe's image
  // Scale: internal camera path and metric body position at the start of the interval.
  Eigen::Isometry3d T_world_cam_internal = Eigen::Isometry3d::Identity();
  Eigen::Vector3d scale_anchor_vo = Eigen::Vector3d::Zero(), scale_anchor_m = Eigen::Vector3d::Zero();
  int scale_frames = -1;  ///< frames since the anchor; -1: no anchor

  std::int64_t extrapolation_ns() const { return seconds_to_ns(opt.max_position_extrapolation_s); }

  /// R_camprev_camcur from the gyro over [t0, t1], or nullopt.
  std::optional<Eigen::Matrix3d> camera_rotation(std::int64_t t0, std::int64_t t1) const {
    const auto dR = gyro.rotation_between(t0, t1, seconds_to_ns(opt.max_gyro_gap_s), opt.gyro_bias_radps);
    if (!dR) return std::nullopt;
    return Eigen::Matrix3d(R_body_cam.transpose() * (*dR) * R_body_cam);
  }

  /// Camera position in the world from the metric body position and the camera attitude.
  /// max_extrapolation_ns: how far outside the held positions t may be (the last/first one is
  /// used there); default max_position_extrapolation_s.
  std::optional<Eigen::Vector3d> camera_position(std::int64_t t, const Eigen::Matrix3d& R_world_cam,
                                                 std::optional<std::int64_t> max_extrapolation_ns = {}) const {
    const auto p = positions.at(t, max_extrapolation_ns.value_or(extrapolation_ns()));
    if (!p) return std::nullopt;
    const Eigen::Matrix3d R_world_body = R_world_cam * R_body_cam.transpose();
    return Eigen::Vector3d(*p + R_world_body * opt.T_body_cam.translation());
  }

  void start_bootstrap(std::int64_t t, const cv::Mat& image) {
    // The keyframe's rotation from the vehicle's gravity-referenced attitude when there is one
    // (add_attitude): the bootstrap expresses the metric displacement in it.
    if (const auto T_wb = attitudes.at(t, extrapolation_ns())) {
      T_world_cam.linear() = T_wb->linear() * R_body_cam;
      ++counters.attitude_anchors;
    }
    depth.start_keyframe(image, t);
    kf_t_ns = t;
    std::swap(kf_pyramid, pyramid);
    bootstrapping = true;
    bootstrap_frames = 0;
    T_world_kf = T_world_cam;
    T_cur_kf.setIdentity();
    const auto p = camera_position(t, T_world_cam.linear());
    kf_has_metric = p.has_value();
    if (p) {
      kf_cam_pos_w = *p;
      T_world_cam.translation() = *p;
      T_world_kf = T_world_cam;
    }
    scale.reset(1.0);
    scale_frames = -1;
    ++kf_id;
    ++counters.keyframes;
  }

  void update_scale(std::int64_t t) {
    const auto p = positions.at(t, extrapolation_ns());
    if (!p) {
      scale_frames = -1;
      return;
    }
    if (scale_frames < 0) {
      scale_anchor_vo = T_world_cam_internal.translation();
      scale_anchor_m = *p;
      scale_frames = 0;
      return;
    }
    if (++scale_frames < opt.scale_interval_frames) return;
    scale.add_interval(T_world_cam_internal.translation() - scale_anchor_vo, *p - scale_anchor_m);
    scale_anchor_vo = T_world_cam_internal.translation();
    scale_anchor_m = *p;
    scale_frames = 0;
  }

  /// Makes the current metric scale the map's unit (fold_scale_into_map): depths and buffered
  /// translations times s, the motion model and the open scale interval in the new unit, the
  /// scale estimate divided by s (~1 afterwards). Only with a full scale window: right after a
  /// bootstrap the estimate is still the initial guess.
  void fold_scale() {
    if (!opt.fold_scale_into_map || scale.window_fill() < static_cast<std::size_t>(opt.scale.window)) return;
    const double s = scale.scale();
    if (!std::isfinite(s) || !(s > 0.0) || std::abs(s - 1.0) < 1e-4) return;
    if (!depth.rescale(s)) return;
    T_cur_last.translation() *= s;
    T_cur_kf.translation() *= s;
    // The internal path only enters differences (scale intervals): both ends in the new unit.
    T_world_cam_internal.translation() *= s;
    scale_anchor_vo *= s;
    scale.change_unit(s);
    ++counters.scale_folds;
  }

  /// Applies the frame-to-frame motion T_cur_prev (internal units) to the reported poses.
  void advance_poses(const Eigen::Isometry3d& T_curr_prev) {
    const Eigen::Isometry3d T_prev_cur = T_curr_prev.inverse();
    T_world_cam_internal = T_world_cam_internal * T_prev_cur;
    Eigen::Isometry3d step = T_prev_cur;
    step.translation() *= scale.scale();
    T_world_cam = T_world_cam * step;
    T_world_cam.linear() = Eigen::Quaterniond(T_world_cam.linear()).normalized().toRotationMatrix();
  }

  VoFrameResult bootstrap_frame(std::int64_t t, const std::optional<Eigen::Matrix3d>& R_last_cur, VoFrameResult res) {
    res.status = VoStatus::kInitialising;
    // Prior pose relative to the keyframe: rotation from the gyro, translation from the
    // metric displacement of the camera expressed in the keyframe's camera frame.
    Eigen::Isometry3d T_kf_cur = T_cur_kf.inverse();
    if (R_last_cur) T_kf_cur.linear() = T_kf_cur.linear() * (*R_last_cur);
    const Eigen::Matrix3d R_world_cur = T_world_kf.linear() * T_kf_cur.linear();
    const auto p = camera_position(t, R_world_cur);
    if (p && !kf_has_metric) {
      // The keyframe was taken before any metric position came (the vehicle's state reaches
      // the base station over the radio link). Its own position may have come since; if not,
      // its baseline is unknown (taking this frame's position for it made a moving vehicle's
      // baseline short by the distance flown since, and every depth a few times too near:
      // phantom obstacles in a closed-loop flight), so the bootstrap starts again here.
      // Only a position at or around the keyframe's stamp (none extrapolated: 0.1 s at cruise
      // speed is several times the bootstrap's baseline).
      if (const auto p_kf = camera_position(kf_t_ns, T_world_kf.linear(), 0)) {
        kf_cam_pos_w = *p_kf;
        kf_has_metric = true;
        T_world_kf.translation() = *p_kf;
      } else {
        ++counters.bootstrap_restarts;
        start_bootstrap(t, undistorted);
        res.is_new_keyframe = true;
        return res;
      }
    }
    if (p) T_kf_cur.translation() = T_world_kf.linear().transpose() * (*p - kf_cam_pos_w);
    const Eigen::Isometry3d T_cur_kf_new = T_kf_cur.inverse();
    const Eigen::Isometry3d T_curr_prev = T_cur_kf_new * T_cur_kf.inverse();
    T_cur_last = T_curr_prev;
    T_cur_kf = T_cur_kf_new;
    T_world_cam = T_world_kf * T_kf_cur;
    T_world_cam_internal = T_world_cam;
    if (p && T_kf_cur.translation().norm() >= opt.init_min_baseline_m) {
      auto t0 = Clock::now();
      depth.observe(undistorted, t, T_cur_kf);
      res.mapping_ms = ms_since(t0);
      t0 = Clock::now();
      depth.regularize();
      res.regularize_ms = ms_since(t0);
    }
    res.depth_coverage = depth.coverage();
    if (res.depth_coverage >= opt.init_min_coverage) {
      bootstrapping = false;  // track from the next frame
      return res;
    }
    // A bootstrap keyframe that never gathers depth (started inside a trunk, on a blank view, or
    // left behind by a fast motion) would hold the VO in initialisation for ever: once the view
    // has moved on (baseline or rotation) or enough frames have passed, start again from here.
    ++bootstrap_frames;
    const double rotated_rad = Eigen::AngleAxisd(T_kf_cur.linear()).angle();
    if (T_kf_cur.translation().norm() > opt.init_max_baseline_m || rotated_rad > opt.init_max_rotation_rad ||
        bootstrap_frames >= opt.init_max_frames) {
      ++counters.bootstrap_restarts;
      start_bootstrap(t, undistorted);
      res.is_new_keyframe = true;
    }
    return res;
  }

  VoFrameResult track_frame(std::int64_t t, const std::optional<Eigen::Matrix3d>& R_last_cur, VoFrameResult res) {
    // Constant velocity, rotation from the gyro (seed Eq. 6: the optimisation starts at xi_imu).
    Eigen::Isometry3d motion = T_cur_last;
    if (opt.use_imu_prior && R_last_cur) {
      motion.linear() = R_last_cur->transpose();
      res.imu_prior_used = true;
    }
    const Eigen::Isometry3d guess = motion * T_cur_kf;
    const auto t_track = Clock::now();
    reference.build(kf_pyramid, depth.inv_depth(), depth.inv_depth_var(), opt.tracker.finest_level,
                    opt.tracker.coarsest_level, static_cast<float>(opt.tracker.min_reference_gradient),
                    static_cast<std::size_t>(opt.tracker.max_points_per_level));
    RotationPrior prior;
    const bool with_prior = opt.use_imu_prior && R_last_cur && opt.imu_rotation_prior_sigma_rad > 0.0;
    if (with_prior) {
      prior.R_frame_kf = R_last_cur->transpose() * T_cur_kf.linear();
      prior.sigma_rad = opt.imu_rotation_prior_sigma_rad;
    }
    const TrackResult tr = tracker.track(reference, pyramid, guess, with_prior ? &prior : nullptr);
    res.tracking_ms = ms_since(t_track);
    res.tracking = tr;
    res.usable_fraction = tr.usable_fraction;
    res.residual_rms = tr.residual_rms;
    if (!tr.ok()) {
      ++counters.tracking_losses;
      ++consecutive_lost;
      res.status = VoStatus::kLost;
      // Dead reckoning on the prediction keeps the reported pose continuous.
      advance_poses(guess * T_cur_kf.inverse());
      T_cur_last = guess * T_cur_kf.inverse();
      T_cur_kf = guess;
      scale_frames = -1;
      if (consecutive_lost >= opt.lost_frames_before_reinit) {
        ++counters.reinitialisations;
        consecutive_lost = 0;
        start_bootstrap(t, undistorted);
        res.is_new_keyframe = true;
      }
      res.depth_coverage = depth.coverage();
      return res;
    }
    consecutive_lost = 0;
    res.status = VoStatus::kTracking;
    T_cur_last = tr.T_frame_kf * T_cur_kf.inverse();
    advance_poses(T_cur_last);
    T_cur_kf = tr.T_frame_kf;
    update_scale(t);
    const double rel_dist = T_cur_kf.translation().norm() * reference.mean_inverse_depth();
    auto t_map = Clock::now();
    if (rel_dist > opt.keyframe_distance_fraction || tr.usable_fraction < opt.keyframe_min_usable_fraction) {
      depth.propagate_to_new_keyframe(undistorted, t, T_cur_kf);
      res.mapping_ms = ms_since(t_map);
      t_map = Clock::now();
      depth.regularize();
      res.regularize_ms = ms_since(t_map);
      std::swap(kf_pyramid, pyramid);
      T_world_kf = T_world_cam;
      T_cur_kf.setIdentity();
      ++kf_id;
      ++counters.keyframes;
      res.is_new_keyframe = true;
      fold_scale();
    } else if (rel_dist >= opt.min_observe_baseline_fraction) {
      depth.observe(undistorted, t, T_cur_kf);
      res.mapping_ms = ms_since(t_map);
      t_map = Clock::now();
      depth.regularize();
      res.regularize_ms = ms_since(t_map);
    }
    res.depth_coverage = depth.coverage();
    return res;
  }
};

Eigen::Isometry3d DirectVoOptions::default_T_body_cam() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  // Camera x right = body -y, y down = body -z, z forward = body +x (config/sensors/sim.yaml).
  T.linear().col(0) = -Eigen::Vector3d::UnitY();
  T.linear().col(1) = -Eigen::Vector3d::UnitZ();
  T.linear().col(2) = Eigen::Vector3d::UnitX();
  T.translation() = Eigen::Vector3d(0.08, 0.0, 0.02);
  return T;
}

const char* vo_status_name(VoStatus s) {
  switch (s) {
    case VoStatus::kInitialising: return "initialising";
    case VoStatus::kTracking: return "tracking";
    case VoStatus::kLost: return "lost";
    case VoStatus::kRejected: return "rejected";
  }
  return "?";
}

const char* frame_rejection_name(FrameRejection r) {
  switch (r) {
    case FrameRejection::kNone: return "none";
    case FrameRejection::kEmpty: return "empty image";
    case FrameRejection::kWrongType: return "image is not CV_8UC1";
    case FrameRejection::kWrongSize: return "image size differs from the configured camera";
    case FrameRejection::kOutOfOrder: return "stamp not after the previous frame";
  }
  return "?";
}

DirectVo::DirectVo(const DirectVoOptions& options) {
  options.validate();
  impl_ = std::make_unique<Impl>(options);
}
DirectVo::~DirectVo() = default;
DirectVo::DirectVo(DirectVo&&) noexcept = default;
DirectVo& DirectVo::operator=(DirectVo&&) noexcept = default;

bool DirectVo::add_gyro(std::int64_t t_ns, const Eigen::Vector3d& w) {
  const bool ok = impl_->gyro.add(t_ns, w) == SampleStatus::kAccepted;
  if (!ok) ++impl_->counters.gyro_rejected;
  return ok;
}

bool DirectVo::add_metric_position(std::int64_t t_ns, const Eigen::Vector3d& p) {
  const bool ok = impl_->positions.add(t_ns, p) == SampleStatus::kAccepted;
  if (!ok) ++impl_->counters.positions_rejected;
  return ok;
}

bool DirectVo::add_attitude(std::int64_t t_ns, const Eigen::Quaterniond& q_world_body) {
  const bool finite = std::isfinite(q_world_body.w()) && std::isfinite(q_world_body.x()) &&
                      std::isfinite(q_world_body.y()) && std::isfinite(q_world_body.z()) && q_world_body.norm() > 0.5;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (finite) T.linear() = q_world_body.normalized().toRotationMatrix();
  const bool ok = finite && impl_->attitudes.add(t_ns, T) == geometry::PoseSampleStatus::kAccepted;
  if (!ok) ++impl_->counters.attitudes_rejected;
  return ok;
}

VoFrameResult DirectVo::process_frame(std::int64_t t_ns, const cv::Mat& image_u8) {
  Impl& m = *impl_;
  VoFrameResult res;
  res.t_ns = t_ns;
  const auto reject = [&](FrameRejection why, std::uint64_t& counter) {
    ++counter;
    res.status = VoStatus::kRejected;
    res.rejection = why;
    res.T_world_cam = m.T_world_cam;
    res.scale = m.scale.scale();
    res.keyframe_id = m.kf_id;
    return res;
  };
  if (image_u8.empty()) return reject(FrameRejection::kEmpty, m.counters.rejected_empty);
  if (image_u8.type() != CV_8UC1) return reject(FrameRejection::kWrongType, m.counters.rejected_type);
  if (image_u8.cols != m.opt.camera.width || image_u8.rows != m.opt.camera.height) {
    return reject(FrameRejection::kWrongSize, m.counters.rejected_size);
  }
  if (m.have_frame && t_ns <= m.last_t_ns) return reject(FrameRejection::kOutOfOrder, m.counters.rejected_out_of_order);
  ++m.counters.frames_processed;

  const auto t_pre = Clock::now();
  m.undistorter.apply(image_u8, m.undistorted);
  m.pyramid.build(m.undistorted, m.undistorter.output_intrinsics(), m.opt.tracker.coarsest_level + 1,
                  m.opt.tracker.finest_level);
  const double preprocess_ms = ms_since(t_pre);
  if (!m.have_frame) {
    m.T_world_cam.setIdentity();
    m.T_world_cam.linear() = m.opt.initial_R_world_body * m.R_body_cam;
    m.start_bootstrap(t_ns, m.undistorted);
    m.have_frame = true;
    m.last_t_ns = t_ns;
    res.status = VoStatus::kInitialising;
    res.is_new_keyframe = true;
  } else {
    const auto R_last_cur = m.camera_rotation(m.last_t_ns, t_ns);
    if (!R_last_cur && (m.opt.use_imu_prior || m.bootstrapping)) ++m.counters.gyro_gaps;
    res = m.bootstrapping ? m.bootstrap_frame(t_ns, R_last_cur, res) : m.track_frame(t_ns, R_last_cur, res);
    m.last_t_ns = t_ns;
  }
  // Side inputs older than this frame are no longer needed (bounded memory).
  m.gyro.drop_before(t_ns);
  m.positions.drop_before(t_ns - seconds_to_ns(2.0));
  res.T_world_cam = m.T_world_cam;
  res.scale = m.scale.scale();
  res.keyframe_id = m.kf_id;
  res.depth_coverage = m.depth.coverage();
  res.preprocess_ms = preprocess_ms;
  return res;
}

namespace {
/// NaN where the validity counter is below report_min_validity or the relative standard
/// deviation sqrt(var) / d exceeds report_max_rel_sigma (the output rules of DirectVoOptions).
void mask_unreported(const semidense::KeyframeDepthMap& map, const DirectVoOptions& o, cv::Mat& out) {
  if (o.report_min_validity <= 0 && o.report_max_rel_sigma <= 0.0) return;
  const float cap2 = static_cast<float>(o.report_max_rel_sigma * o.report_max_rel_sigma);
  for (int r = 0; r < out.rows; ++r) {
    const std::int16_t* v = map.validity().ptr<std::int16_t>(r);
    const float* d = map.inv_depth().ptr<float>(r);
    const float* var = map.inv_depth_var().ptr<float>(r);
    float* o_row = out.ptr<float>(r);
    for (int c = 0; c < out.cols; ++c) {
      const bool low_validity = v[c] < o.report_min_validity;
      const bool uncertain = cap2 > 0.0f && var[c] > cap2 * d[c] * d[c];  // false for NaN
      if (low_validity || uncertain) o_row[c] = std::numeric_limits<float>::quiet_NaN();
    }
  }
}
}  // namespace

cv::Mat DirectVo::keyframe_inv_depth_per_m() const {
  if (!impl_->depth.has_keyframe()) return {};
  cv::Mat out;
  impl_->depth.inv_depth().convertTo(out, CV_32FC1, 1.0 / impl_->scale.scale());
  mask_unreported(impl_->depth, impl_->opt, out);
  return out;
}

cv::Mat DirectVo::keyframe_inv_depth_var() const {
  if (!impl_->depth.has_keyframe()) return {};
  const double s = impl_->scale.scale();
  cv::Mat out;
  impl_->depth.inv_depth_var().convertTo(out, CV_32FC1, 1.0 / (s * s));
  mask_unreported(impl_->depth, impl_->opt, out);
  return out;
}

cv::Mat DirectVo::keyframe_depth_m() const {
  const cv::Mat d = keyframe_inv_depth_per_m();
  if (d.empty()) return {};
  cv::Mat z;
  cv::divide(1.0, d, z);  // NaN stays NaN
  return z;
}

semidense::DepthHypotheses DirectVo::hypotheses() const {
  return semidense::make_hypotheses(keyframe_inv_depth_per_m(), keyframe_inv_depth_var());
}

Eigen::Isometry3d DirectVo::T_world_keyframe() const { return impl_->T_world_kf; }
std::uint64_t DirectVo::keyframe_id() const { return impl_->kf_id; }
bool DirectVo::has_keyframe() const { return impl_->depth.has_keyframe(); }
double DirectVo::scale() const { return impl_->scale.scale(); }
const VoCounters& DirectVo::counters() const { return impl_->counters; }
const DirectVoOptions& DirectVo::options() const { return impl_->opt; }
const PinholeIntrinsics& DirectVo::camera() const { return impl_->undistorter.output_intrinsics(); }

}  // namespace mav::direct_vo
