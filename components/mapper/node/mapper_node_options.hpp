#pragma once
// The mapper node's options (config/mapper/*.yaml): the maps' own options (key `mapper:`), where
// the depth comes from, the camera mount, how old an input may be, the box of obstacles handed
// to the planner at every depth map, and how often the full trees go out for viewers.
#include <string>

#include <Eigen/Geometry>

#include "mav_config/config.hpp"
#include "mav_mapper/mapper_options.hpp"

namespace mav::mapper {

struct MapperNodeOptions {
  MapperOptions mapper;
  /// "vo": the direct VO's semi-dense depth (vo/depth) placed with the vehicle's state (the
  /// flight system); "truth": the simulator's true depth (sim/depth) at the true pose — the
  /// oracle baseline of the Fig. 9 comparison, an upper bound no real vehicle has.
  std::string input = "vo";
  /// "truth" input only: the relative depth uncertainty the oracle's near and far maps are built
  /// with (near z / (1 + s), far z / (1 - s); 0 = the three maps coincide). The VO's own sigma
  /// puts the flight system's near map nearer than the truth; an oracle without it would plan
  /// with less margin than the system it is the ceiling of (docs/results.md, issue 7).
  double truth_relative_depth_sigma = 0.05;
  /// Front camera mount, p_body = T_body_cam p_cam (config/sensors/sim.yaml: 8 cm ahead, 2 cm up).
  Eigen::Isometry3d T_body_cam = default_T_body_cam();
  /// A depth map whose camera frame is older than the newest vehicle state by more than this is
  /// stale (a link backlog): dropped and counted, s.
  double max_depth_age_s = 2.0;
  /// A depth map's keyframe pose is looked up at its stamp; this much outside the pose history
  /// is still accepted (the nearest sample), s.
  double pose_tolerance_s = 0.1;
  /// The box around the vehicle whose occupied voxels go to the planner (map/obstacles), m: it
  /// must cover the 5 m library plus the vehicle's radius in every direction.
  double obstacles_half_xy_m = 7.0;
  double obstacles_half_z_m = 2.0;
  /// The three OctoMaps (binary) for viewers, Hz: a whole tree is large, viewers need few.
  double octomap_rate_hz = 1.0;
  /// Voxels outside the local window are dropped this often, s.
  double crop_period_s = 1.0;
  /// Where `.bt` files of the three trees are written when the node stops ("" = not written);
  /// the --save flag sets it too.
  std::string save_dir;

  static Eigen::Isometry3d default_T_body_cam();
  /// Keys mapper, input, truth_relative_depth_sigma, T_body_cam, max_depth_age_s, pose_tolerance_s, obstacles_half_xy_m,
  /// obstacles_half_z_m, octomap_rate_hz, crop_period_s, save_dir; unknown keys refused.
  static MapperNodeOptions from_config(const config::Node& node);
};

}  // namespace mav::mapper
