#include "mav_state_estimator/state_estimator.hpp"

#include <cmath>

#include "mav_state_estimator/so3.hpp"

namespace mav::state_estimator {

namespace {

constexpr double kNsToS = 1e-9;

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

}  // namespace

std::array<double, 49> VehicleStateEstimate::covariance_row_major() const {
  std::array<double, 49> out{};
  for (int r = 0; r < 7; ++r) {
    for (int c = 0; c < 7; ++c) out[static_cast<std::size_t>(r * 7 + c)] = covariance(r, c);
  }
  return out;
}

StateEstimator::StateEstimator(const StateEstimatorOptions& options)
    : options_(options), attitude_(options.attitude), tracker_(options.camera, options.flow) {
  options_.validate();
}

void StateEstimator::initialize(const InitialState& initial) {
  initial_ = initial;
  attitude_.initialize(initial.q_world_body);
  start_filter(initial.pos_w_m, initial.vel_w_mps);
}

void StateEstimator::start_filter(const Eigen::Vector3d& pos_w_m, const Eigen::Vector3d& vel_w_mps) {
  const FilterOptions& f = options_.filter;
  VelocityFilter::Matrix6 P = VelocityFilter::Matrix6::Zero();
  const double sp = f.initial_position_sigma_m, sv = f.initial_velocity_sigma_mps;
  P.diagonal() << sp * sp, sp * sp, 1e4, sv * sv, sv * sv, sv * sv;  // z unknown until the first range
  filter_.initialize(Eigen::Vector3d(pos_w_m.x(), pos_w_m.y(), 0.0), vel_w_mps, P);
  yaw_variance_rad2_ = 0.0;
}

Eigen::Vector3d StateEstimator::accel_world(const Eigen::Vector3d& accel_body_mps2) const {
  // a = R_world_body f + g_world, g_world = (0, 0, -g).
  return attitude_.q_world_body() * accel_body_mps2 - Eigen::Vector3d(0.0, 0.0, options_.attitude.gravity_mps2);
}

InputResult StateEstimator::ignored(const char* reason, std::uint64_t& counter) {
  ++counter;
  return {InputStatus::kIgnored, reason, std::nullopt};
}

InputResult StateEstimator::rejected(const char* reason, std::uint64_t& counter) {
  ++counter;
  return {InputStatus::kRejected, reason, std::nullopt};
}

VehicleStateEstimate StateEstimator::state(StateSource source) const {
  VehicleStateEstimate s;
  s.t_ns = last_imu_t_ns_;
  s.source = source;
  s.q_world_body = attitude_.q_world_body();
  s.pos_w_m = filter_.pos_w_m();
  s.vel_w_mps = filter_.vel_w_mps();
  s.yaw_rad = yaw_of(s.q_world_body);
  s.yaw_rate_radps = (s.q_world_body * attitude_.corrected_rate(last_gyro_radps_)).z();
  s.height_agl_m = s.pos_w_m.z();
  s.covariance.setZero();
  s.covariance.topLeftCorner<6, 6>() = filter_.covariance();
  s.covariance(6, 6) = yaw_variance_rad2_;
  const double max_var = filter_.covariance().diagonal().tail<3>().maxCoeff();
  s.valid = have_imu_ && height_known_ && attitude_.initialized() && s.pos_w_m.allFinite() &&
            s.vel_w_mps.allFinite() &&
            max_var <= options_.filter.max_velocity_sigma_mps * options_.filter.max_velocity_sigma_mps;
  return s;
}

InputResult StateEstimator::on_imu(const ImuInput& imu) {
  if (!finite(imu.gyro_radps) || !finite(imu.accel_mps2)) {
    return rejected("IMU sample with a non-finite value", counters_.imu_rejected_nonfinite);
  }
  if (have_imu_ && imu.t_ns <= last_imu_t_ns_) {
    return rejected("IMU stamp not after the previous one", counters_.imu_rejected_out_of_order);
  }
  if (!have_imu_) {
    if (!attitude_.initialized()) {
      attitude_.initialize(imu.accel_mps2, 0.0);
      start_filter(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    }
    have_imu_ = true;
    last_imu_t_ns_ = imu.t_ns;
    last_gyro_radps_ = imu.gyro_radps;
    last_accel_w_mps2_ = accel_world(imu.accel_mps2);
    ++counters_.imu_used;
    return {InputStatus::kUsed, "", state()};
  }
  const double dt = kNsToS * static_cast<double>(imu.t_ns - last_imu_t_ns_);
  // Across a gap (the sensors restarted, a stalled driver) nothing is known of the rotation or the
  // acceleration in between: the new sample's rate held over the whole gap turned a 1.2 s outage
  // into a 3.3 deg heading error, for good (heading has no absolute reference here). Assume no
  // rotation and no acceleration over the gap instead — a vehicle whose estimator has no inputs
  // is levelled by the controller's failsafe and does not turn — and let the covariance grow.
  const bool gap = dt > options_.filter.max_imu_gap_s;
  if (gap) ++counters_.imu_gaps;
  const Eigen::Vector3d no_rotation = Eigen::Vector3d::Zero();
  const Eigen::Quaterniond dq = gap ? attitude_.propagate(no_rotation, no_rotation, imu.accel_mps2, dt)
                                    : attitude_.propagate(last_gyro_radps_, imu.gyro_radps, imu.accel_mps2, dt);
  dq_since_frame_ = (dq_since_frame_ * dq).normalized();
  const Eigen::Vector3d a_w = accel_world(imu.accel_mps2);
  filter_.predict(gap ? Eigen::Vector3d::Zero() : Eigen::Vector3d(0.5 * (a_w + last_accel_w_mps2_)), dt,
                  options_.filter.accel_noise_mps2_rthz);
  yaw_variance_rad2_ += options_.filter.yaw_noise_rad_rts * options_.filter.yaw_noise_rad_rts * dt;
  last_imu_t_ns_ = imu.t_ns;
  last_gyro_radps_ = imu.gyro_radps;
  last_accel_w_mps2_ = a_w;
  ++counters_.imu_used;
  return {InputStatus::kUsed, "", state()};
}

InputResult StateEstimator::on_range(const RangeInput& range) {
  if (have_range_ && range.t_ns <= last_range_t_ns_) {
    return rejected("range stamp not after the previous one", counters_.range_rejected_out_of_order);
  }
  if (have_imu_ && kNsToS * static_cast<double>(last_imu_t_ns_ - range.t_ns) > options_.filter.max_sync_skew_s) {
    return rejected("range sample older than the IMU clock by more than max_sync_skew_s",
                    counters_.range_rejected_stale);
  }
  have_range_ = true;
  last_range_t_ns_ = range.t_ns;
  if (std::isnan(range.range_m)) return ignored("range dropout (NaN)", counters_.range_dropout);
  if (range.range_m == -INFINITY) return ignored("range too close (-inf)", counters_.range_too_close);
  if (range.range_m == INFINITY) return ignored("no range return (+inf)", counters_.range_no_return);
  if (!(range.range_m >= 0.0)) return rejected("negative range", counters_.range_rejected_nonfinite);
  if (!attitude_.initialized()) return ignored("range before the first IMU sample", counters_.range_tilted);
  // Flat ground: the beam along body -z of length r reaches r cos(tilt) below the body.
  const double cos_tilt = (attitude_.q_world_body() * Eigen::Vector3d::UnitZ()).z();
  if (cos_tilt < std::cos(options_.filter.max_tilt_rad)) {
    return ignored("body tilted beyond max_tilt_rad", counters_.range_tilted);
  }
  const double height = range.range_m * cos_tilt;
  const double sigma = options_.filter.range_noise_m;
  if (!height_known_) {
    // First height: take it as it is (the prior on z is uninformative).
    VelocityFilter::Matrix6 P = filter_.covariance();
    const Eigen::Vector3d p(filter_.pos_w_m().x(), filter_.pos_w_m().y(), height);
    P.row(2).setZero();
    P.col(2).setZero();
    P(2, 2) = sigma * sigma;
    filter_.initialize(p, filter_.vel_w_mps(), P);
    height_known_ = true;
  } else if (!filter_.update_z(height, sigma, options_.filter.range_gate_sigma)) {
    return ignored("height innovation beyond range_gate_sigma", counters_.range_gated);
  }
  ++counters_.range_used;
  return {InputStatus::kUsed, "", std::nullopt};
}

InputResult StateEstimator::on_frame(const FrameInput& frame) {
  const DownCameraModel& cam = options_.camera;
  if (frame.image_u8.empty() || frame.image_u8.type() != CV_8UC1 || frame.image_u8.cols != cam.width_px ||
      frame.image_u8.rows != cam.height_px) {
    return rejected("frame is not CV_8UC1 of the camera model's width and height", counters_.frame_rejected_wrong_size);
  }
  if (have_frame_ && frame.t_ns <= last_frame_t_ns_) {
    return rejected("frame stamp not after the previous one", counters_.frame_rejected_out_of_order);
  }
  if (!have_imu_) return ignored("frame before the first IMU sample", counters_.frame_waiting_for_imu);
  const double skew = kNsToS * static_cast<double>(frame.t_ns - last_imu_t_ns_);
  if (std::abs(skew) > options_.filter.max_sync_skew_s) {
    return rejected("frame stamp more than max_sync_skew_s from the IMU clock", counters_.frame_rejected_stale);
  }
  // Gyro rotation from the previous frame to this one: what was integrated up to the last IMU
  // sample, extended (or cut back) to the frame's stamp with the last rate.
  const Eigen::Quaterniond tail = so3_exp(attitude_.corrected_rate(last_gyro_radps_) * skew);
  const Eigen::Quaterniond R_b0_b1 = (dq_since_frame_ * tail).normalized();
  dq_since_frame_ = tail.conjugate();

  const double dt = have_frame_ ? kNsToS * static_cast<double>(frame.t_ns - last_frame_t_ns_) : 0.0;
  if (have_frame_ && dt > options_.flow.max_frame_gap_s) {
    tracker_.reset();
    ++counters_.frame_gap_restarts;
  }
  have_frame_ = true;
  last_frame_t_ns_ = frame.t_ns;
  last_frame_ = FrameDiagnostics{};
  if (!tracker_.has_previous()) {
    tracker_.track(frame.image_u8);
    return ignored("first frame (nothing to track from)", counters_.frame_first);
  }
  last_frame_.tracks = tracker_.track(frame.image_u8);
  if (!height_known_) return ignored("no height yet (no valid range)", counters_.frame_no_height);

  const Eigen::Matrix3d R_wb = attitude_.q_world_body().toRotationMatrix();
  if (R_wb(2, 2) < std::cos(options_.filter.max_tilt_rad)) {
    return ignored("body tilted beyond max_tilt_rad", counters_.frame_no_height);
  }
  const Eigen::Matrix3d R_bc = cam.T_body_cam.linear();
  const Eigen::Matrix3d R_wc = R_wb * R_bc;
  const double height_cam = filter_.pos_w_m().z() + (R_wb * cam.T_body_cam.translation()).z();
  if (!(height_cam >= options_.filter.min_height_m)) {
    return ignored("camera below min_height_m", counters_.frame_no_height);
  }
  const Eigen::Matrix3d R_c1_c0 = R_bc.transpose() * R_b0_b1.toRotationMatrix().transpose() * R_bc;
  const Eigen::Vector3d up_cam1 = R_wc.transpose() * Eigen::Vector3d::UnitZ();
  last_frame_.fit = fit_flow_motion(last_frame_.tracks.prev_px, last_frame_.tracks.curr_px, cam, R_c1_c0, up_cam1,
                                    height_cam, options_.flow);
  if (last_frame_.fit.status != FlowFitStatus::kOk) {
    // Textureless ground or a failed fit: coast on the IMU, the covariance keeps growing.
    return ignored("too few inlier flow points (textureless ground)", counters_.frame_textureless);
  }
  update_from_fit(last_frame_.fit, dt, R_wc);
  return {InputStatus::kUsed, "", state(StateSource::kCameraUpdate)};
}

void StateEstimator::update_from_fit(const FlowFit& fit, double dt, const Eigen::Matrix3d& R_wc) {
  const FilterOptions& f = options_.filter;
  const DownCameraModel& cam = options_.camera;
  const Eigen::Matrix3d R_wb = attitude_.q_world_body().toRotationMatrix();
  const Eigen::Matrix3d R_bc = cam.T_body_cam.linear();
  // The camera's velocity (mean over the interval), then the body origin's: v_cam = v + w x r.
  const Eigen::Vector3d v_cam_b = R_bc * (fit.t_cam_m / dt);
  const Eigen::Vector3d omega_b = attitude_.corrected_rate(last_gyro_radps_);
  const Eigen::Vector3d v_b = v_cam_b - omega_b.cross(cam.T_body_cam.translation());
  // The mean velocity belongs to the middle of the interval: carry it to the frame's stamp.
  const Eigen::Vector3d v_w = R_wb * v_b + last_accel_w_mps2_ * (0.5 * dt);

  // Measurement covariance: the fit's, a floor for what the fit cannot see (its residuals are
  // optimistic with correlated KLT errors), the height's uncertainty (v scales with it) and
  // the heading's (it rotates v about z).
  Eigen::Matrix3d R = R_wc * fit.covariance.topLeftCorner<3, 3>() * R_wc.transpose() / (dt * dt);
  R.diagonal() += Eigen::Vector3d(f.flow_noise_mps * f.flow_noise_mps, f.flow_noise_mps * f.flow_noise_mps,
                                  f.flow_noise_z_mps * f.flow_noise_z_mps);
  const double h = std::max(filter_.pos_w_m().z(), options_.filter.min_height_m);
  R += v_w * v_w.transpose() * (filter_.covariance()(2, 2) / (h * h));
  const Eigen::Vector3d dv_dyaw = Eigen::Vector3d::UnitZ().cross(v_w);
  R += dv_dyaw * dv_dyaw.transpose() * yaw_variance_rad2_;
  last_frame_.vel_meas_w_mps = v_w;
  last_frame_.vel_meas_covariance = R;

  if (filter_.update_velocity(v_w, R, f.velocity_gate_chi2)) {
    gated_in_row_ = 0;
    ++counters_.frame_used;
  } else if (++gated_in_row_ >= f.max_gated_frames) {
    // The camera has disagreed for several frames in a row: the filter drifted (a long coast),
    // not the camera. Restart the velocity from the measurement.
    VelocityFilter::Matrix6 P = filter_.covariance();
    P.bottomRows<3>().setZero();
    P.rightCols<3>().setZero();
    P.bottomRightCorner<3, 3>() = R;
    filter_.initialize(filter_.pos_w_m(), v_w, P);
    gated_in_row_ = 0;
    ++counters_.frame_velocity_resets;
    ++counters_.frame_used;
  } else {
    ++counters_.frame_gated;
  }
  // The yaw the gyro missed, about body z: the camera's optical-axis rotation mapped to body.
  const double dpsi_body = (-(R_bc * Eigen::Vector3d(0.0, 0.0, fit.dpsi_cam_rad))).z();
  attitude_.correct_yaw(dpsi_body, dt);
  const double sv = options_.attitude.yaw_vision_gain * f.yaw_vision_sigma_rad;
  yaw_variance_rad2_ += sv * sv;
}

}  // namespace mav::state_estimator
