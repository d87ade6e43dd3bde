#include <cmath>
#include <numbers>
#include <sstream>

#include "mav_direct_vo/direct_vo.hpp"

namespace mav::direct_vo {

namespace {

const char* const kName = "direct_vo::DirectVoOptions";

void check_in(const std::string& key, double v, double lo, double hi) {
  config::check_in_range(kName, key, v, {lo, hi});
}

Eigen::Matrix3d rpy_deg(const std::vector<double>& rpy) {
  constexpr double d = std::numbers::pi / 180.0;
  return (Eigen::AngleAxisd(rpy[2] * d, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy[1] * d, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy[0] * d, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

bool is_rotation(const Eigen::Matrix3d& R) {
  return R.allFinite() && (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-6 && R.determinant() > 0.0;
}

}  // namespace

void DirectVoOptions::validate() const {
  if (!camera.valid()) throw config::ConfigError(kName, "camera", "positive focal lengths and size", "");
  check_in("camera.width", camera.width >> tracker.coarsest_level, 8, 1e6);
  check_in("camera.height", camera.height >> tracker.coarsest_level, 6, 1e6);
  for (double c : {distortion.k1, distortion.k2, distortion.p1, distortion.p2}) check_in("distortion", c, -10.0, 10.0);
  if (!is_rotation(T_body_cam.linear()) || !T_body_cam.translation().allFinite()) {
    throw config::ConfigError(kName, "T_body_cam", "a rigid transform", "");
  }
  if (!is_rotation(initial_R_world_body)) throw config::ConfigError(kName, "initial_rpy_deg", "a rotation", "");
  tracker.validate();
  depth.validate();
  check_in("scale.window", scale.window, 1, 1000);
  check_in("scale.lowpass_alpha", scale.lowpass_alpha, 1e-3, 1.0);
  check_in("scale.min_distance_m", scale.min_distance_m, 0.0, 100.0);
  check_in("scale.max_ratio", scale.max_ratio, 1.0, 1e3);
  check_in("scale_interval_frames", scale_interval_frames, 1, 1000);
  check_in("max_gyro_gap_s", max_gyro_gap_s, 1e-4, 1.0);
  check_in("imu_rotation_prior_sigma_rad", imu_rotation_prior_sigma_rad, 0.0, 1.0);
  if (!gyro_bias_radps.allFinite()) throw config::ConfigError(kName, "gyro_bias_radps", "finite numbers", "");
  check_in("max_position_extrapolation_s", max_position_extrapolation_s, 0.0, 10.0);
  check_in("keyframe_distance_fraction", keyframe_distance_fraction, 1e-3, 2.0);
  check_in("keyframe_min_usable_fraction", keyframe_min_usable_fraction, 0.0, 1.0);
  check_in("init_min_coverage", init_min_coverage, 1e-4, 1.0);
  check_in("init_max_baseline_m", init_max_baseline_m, 1e-3, 1000.0);
  check_in("init_max_rotation_rad", init_max_rotation_rad, 1e-3, 3.2);
  check_in("init_max_frames", init_max_frames, 1, 100000);
  check_in("init_min_baseline_m", init_min_baseline_m, 0.0, 10.0);
  check_in("lost_frames_before_reinit", lost_frames_before_reinit, 1, 1000);
  check_in("min_observe_baseline_fraction", min_observe_baseline_fraction, 0.0, 1.0);
  check_in("report_min_validity", report_min_validity, 0, 30000);
  check_in("report_max_rel_sigma", report_max_rel_sigma, 0.0, 100.0);
}

DirectVoOptions DirectVoOptions::from_config(const config::Node& n) {
  DirectVoOptions o;
  if (n.is_null()) return o;
  n.reject_unknown_keys({"camera", "distortion", "T_body_cam", "initial_rpy_deg", "tracker", "depth", "scale",
                         "scale_interval_frames", "fold_scale_into_map", "use_imu_prior", "imu_rotation_prior_sigma_rad", "max_gyro_gap_s", "gyro_bias_radps",
                         "max_position_extrapolation_s", "keyframe_distance_fraction", "keyframe_min_usable_fraction",
                         "init_min_coverage", "init_min_baseline_m", "init_max_baseline_m", "init_max_rotation_rad",
                         "init_max_frames", "lost_frames_before_reinit",
                         "min_observe_baseline_fraction", "report_min_validity", "report_max_rel_sigma"});
  if (n.has("camera")) {
    const config::Node c = n.child("camera");
    c.reject_unknown_keys({"fx", "fy", "cx", "cy", "width", "height"});
    o.camera.width = static_cast<int>(c.get_int("width", o.camera.width, {8, 16384}));
    o.camera.height = static_cast<int>(c.get_int("height", o.camera.height, {8, 16384}));
    o.camera.fx = c.get_double("fx", o.camera.fx, {1e-3, 1e6});
    o.camera.fy = c.get_double("fy", o.camera.fy, {1e-3, 1e6});
    o.camera.cx = c.get_double("cx", 0.5 * (o.camera.width - 1), {-1e5, 1e5});
    o.camera.cy = c.get_double("cy", 0.5 * (o.camera.height - 1), {-1e5, 1e5});
  }
  const std::vector<double> dist = n.get_double_list("distortion", {0, 0, 0, 0}, 4);
  o.distortion = {dist[0], dist[1], dist[2], dist[3]};
  if (n.has("T_body_cam")) {
    const config::Node t = n.child("T_body_cam");
    t.reject_unknown_keys({"xyz_m", "rpy_deg"});
    const std::vector<double> xyz = t.get_double_list("xyz_m", {0.08, 0.0, 0.02}, 3);
    o.T_body_cam.translation() = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
    // rpy_deg rotates the level forward mount (camera z along body x).
    const std::vector<double> rpy = t.get_double_list("rpy_deg", {0, 0, 0}, 3);
    o.T_body_cam.linear() = rpy_deg(rpy) * default_T_body_cam().linear();
  }
  o.initial_R_world_body = rpy_deg(n.get_double_list("initial_rpy_deg", {0, 0, 0}, 3));
  o.tracker = TrackerOptions::from_config(n.child("tracker", false));
  o.depth = semidense::DepthMapOptions::from_config(n.child("depth", false));
  if (n.has("scale")) {
    const config::Node s = n.child("scale");
    s.reject_unknown_keys({"window", "lowpass_alpha", "min_distance_m", "max_ratio"});
    o.scale.window = static_cast<int>(s.get_int("window", o.scale.window, {1, 1000}));
    o.scale.lowpass_alpha = s.get_double("lowpass_alpha", o.scale.lowpass_alpha, {1e-3, 1.0});
    o.scale.min_distance_m = s.get_double("min_distance_m", o.scale.min_distance_m, {0.0, 100.0});
    o.scale.max_ratio = s.get_double("max_ratio", o.scale.max_ratio, {1.0, 1e3});
  }
  o.scale_interval_frames = static_cast<int>(n.get_int("scale_interval_frames", o.scale_interval_frames, {1, 1000}));
  o.fold_scale_into_map = n.get_bool("fold_scale_into_map", o.fold_scale_into_map);
  o.use_imu_prior = n.get_bool("use_imu_prior", o.use_imu_prior);
  o.max_gyro_gap_s = n.get_double("max_gyro_gap_s", o.max_gyro_gap_s, {1e-4, 1.0});
  o.imu_rotation_prior_sigma_rad =
      n.get_double("imu_rotation_prior_sigma_rad", o.imu_rotation_prior_sigma_rad, {0.0, 1.0});
  const std::vector<double> b = n.get_double_list("gyro_bias_radps", {0, 0, 0}, 3);
  o.gyro_bias_radps = Eigen::Vector3d(b[0], b[1], b[2]);
  o.max_position_extrapolation_s = n.get_double("max_position_extrapolation_s", o.max_position_extrapolation_s, {0.0, 10.0});
  o.keyframe_distance_fraction = n.get_double("keyframe_distance_fraction", o.keyframe_distance_fraction, {1e-3, 2.0});
  o.keyframe_min_usable_fraction = n.get_double("keyframe_min_usable_fraction", o.keyframe_min_usable_fraction, {0.0, 1.0});
  o.init_min_coverage = n.get_double("init_min_coverage", o.init_min_coverage, {1e-4, 1.0});
  o.init_max_baseline_m = n.get_double("init_max_baseline_m", o.init_max_baseline_m, {1e-3, 1000.0});
  o.init_max_rotation_rad = n.get_double("init_max_rotation_rad", o.init_max_rotation_rad, {1e-3, 3.2});
  o.init_max_frames = static_cast<int>(n.get_int("init_max_frames", o.init_max_frames, {1, 100000}));
  o.init_min_baseline_m = n.get_double("init_min_baseline_m", o.init_min_baseline_m, {0.0, 10.0});
  o.lost_frames_before_reinit = static_cast<int>(n.get_int("lost_frames_before_reinit", o.lost_frames_before_reinit, {1, 1000}));
  o.min_observe_baseline_fraction = n.get_double("min_observe_baseline_fraction", o.min_observe_baseline_fraction, {0.0, 1.0});
  o.report_min_validity = static_cast<int>(n.get_int("report_min_validity", o.report_min_validity, {0, 30000}));
  o.report_max_rel_sigma = n.get_double("report_max_rel_sigma", o.report_max_rel_sigma, {0.0, 100.0});
  o.validate();
  return o;
}

}  // namespace mav::direct_vo
