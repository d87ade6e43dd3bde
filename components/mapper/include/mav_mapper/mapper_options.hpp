#pragma once
// Options of the three OctoMaps (seed Sec. IV-C) and of how a depth map goes into them.
// Defaults are the flight configuration; from_config() reads the same keys (config::Node, YAML).
#include <cstdint>

#include "mav_config/config.hpp"

namespace mav::mapper {

struct MapperOptions {
  /// Leaf voxel edge, m. 0.2 m resolves the seed's trunks (radius 0.1-0.5 m) at a planner-friendly
  /// voxel count.
  double resolution_m = 0.2;
  /// OctoMap's sensor model: probability that a voxel at a ray's end is occupied (hit) and that
  /// one the ray passed through is (miss). Log-odds updates; OctoMap's defaults.
  double prob_hit = 0.7;
  double prob_miss = 0.4;
  /// Occupancy probabilities are clamped to [clamping_min, clamping_max] so that a voxel can
  /// change its mind within a few frames (a ghost obstacle clears, a moving-in tree appears);
  /// OctoMap's defaults.
  double clamping_min = 0.1192;
  double clamping_max = 0.971;
  /// Rays are cast at most this far, m: a point beyond (or at infinite depth, the far hypothesis
  /// of an uncertain pixel) clears free space up to max_range_m and marks no hit. Monocular depth
  /// beyond ~10 m is too uncertain to be an obstacle (seed Fig. 7), and the planner's horizon is 5 m.
  double max_range_m = 10.0;
  /// Points nearer than this, m (range along the ray), are dropped: nothing is that close to the
  /// camera in flight but the airframe itself and outliers.
  double min_range_m = 0.3;
  /// Use every n-th pixel in x and y. 1 for the semi-dense VO depth; the dense ground-truth depth
  /// of the oracle baseline needs 4 to stay in budget (its ~300k pixels at 1 would oversample
  /// 0.2 m voxels many times over).
  int pixel_stride = 1;
  /// Endpoints below this world height, m, are ground (ground at z = 0 in the simulator's world,
  /// rolling +-0.3 m): their rays still clear free space but the endpoint is not an obstacle
  /// (the planner flies above the ground and would otherwise see a wall of voxels ahead).
  double min_point_height_w_m = 0.25;
  /// A voxel is a hit only when at least this fraction of the pixels a surface filling it would
  /// cover end in it: (fx resolution / (range pixel_stride))^2 pixels at its range, at least 1.
  /// Near the camera a voxel spans thousands of pixels, so a handful ending there is a stereo
  /// outlier, not a trunk (measured: a hovering vehicle's VO put ~40 confident pixels at 0.6-0.7 m
  /// where nothing was within 3 m, and every trajectory then collided); 0.01 asks for 131 pixels
  /// at 0.7 m, 3 at 5 m and 1 from 8 m on (fx 400 px, 0.2 m). 0 = every pixel counts (OctoMap's
  /// insertPointCloud).
  double min_hit_support_fraction = 0.01;
  /// Local window around the vehicle, half extents, m: crop_to_window() drops everything outside,
  /// so memory stays bounded on a long flight (receding horizon needs only the surroundings,
  /// Sec. V-A).
  double window_half_xy_m = 15.0;
  double window_half_z_m = 5.0;
  /// true: the maps accumulate depth maps (the seed's system). false: the reactive baseline — the
  /// maps hold only the latest depth map (cleared before each insert).
  bool memory = true;

  /// Throws config::ConfigError naming the key and its allowed range; never clamps.
  void validate() const;
  /// Keys as the fields above; absent keys keep the defaults, unknown keys are refused.
  static MapperOptions from_config(const config::Node& node);

  /// Largest max_range_m / resolution_m. The ray caster's scratch grid (one byte per voxel) spans
  /// twice the ray length, rounded up to a power of two per side: 128^3 = 2 MB at the defaults
  /// (50 voxels), 256^3 = 16 MB at this limit.
  static constexpr double kMaxRangeVoxels = 120.0;
};

}  // namespace mav::mapper
