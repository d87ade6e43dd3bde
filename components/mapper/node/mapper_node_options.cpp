#include "mapper_node_options.hpp"

#include "mav_config/transform.hpp"

namespace mav::mapper {

Eigen::Isometry3d MapperNodeOptions::default_T_body_cam() {
  // Optical axes (x right, y down, z forward) in a level body (x forward, y left, z up).
  Eigen::Matrix3d R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = Eigen::Vector3d(0.08, 0.0, 0.02);
  return T;
}

MapperNodeOptions MapperNodeOptions::from_config(const config::Node& node) {
  MapperNodeOptions o;
  if (node.is_null()) return o;
  node.reject_unknown_keys({"mapper", "input", "truth_relative_depth_sigma", "T_body_cam", "max_depth_age_s", "pose_tolerance_s",
                            "obstacles_half_xy_m", "obstacles_half_z_m", "octomap_rate_hz", "crop_period_s",
                            "save_dir"});
  if (node.has("mapper")) o.mapper = MapperOptions::from_config(node.child("mapper"));
  o.input = node.get_enum("input", o.input, {"vo", "truth"});
  o.truth_relative_depth_sigma =
      node.get_double("truth_relative_depth_sigma", o.truth_relative_depth_sigma, {0.0, 0.5});
  if (node.has("T_body_cam")) o.T_body_cam = config::get_transform(node.child("T_body_cam"), o.T_body_cam);
  o.max_depth_age_s = node.get_double("max_depth_age_s", o.max_depth_age_s, {0.01, 60.0});
  o.pose_tolerance_s = node.get_double("pose_tolerance_s", o.pose_tolerance_s, {0.0, 5.0});
  o.obstacles_half_xy_m = node.get_double("obstacles_half_xy_m", o.obstacles_half_xy_m, {1.0, 100.0});
  o.obstacles_half_z_m = node.get_double("obstacles_half_z_m", o.obstacles_half_z_m, {0.2, 50.0});
  o.octomap_rate_hz = node.get_double("octomap_rate_hz", o.octomap_rate_hz, {0.0, 30.0});
  o.crop_period_s = node.get_double("crop_period_s", o.crop_period_s, {0.05, 600.0});
  o.save_dir = node.get_string("save_dir", o.save_dir);
  return o;
}

}  // namespace mav::mapper
