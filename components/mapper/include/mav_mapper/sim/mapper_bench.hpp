#pragma once
// The mapper's benchmark on realistic inputs: the direct VO flown through a rendered forest
// (mav_direct_vo_sim's harness) hands over its keyframe inverse depth after every frame; those
// depth maps are then integrated into a MultiHypothesisMap frame by frame and timed. The figure
// to reach: one 640x480 semi-dense depth map into all three maps in <= 15 ms (15 Hz depth, seed
// Sec. IV, on one core). `mav bench mapper` (components/tools) sits on top of run_mapper_benchmark().
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "mav_mapper/depth_frame.hpp"
#include "mav_mapper/hypothesis.hpp"
#include "mav_mapper/mapper_options.hpp"
#include "mav_world/forest.hpp"
#include "mav_world/forest_options.hpp"

namespace mav::mapper::sim {

struct DepthCollectOptions {
  /// The forest; preset "high" (1 tree per 6x6 m^2) or "low" (1 per 12x12 m^2), seed Sec. VI.
  world::ForestOptions forest;
  /// Straight flight at 1.5 m (the path's height), s and m/s.
  double duration_s = 7.0;
  double speed_mps = 1.5;
  double frame_rate_hz = 15.0;
  /// Place each depth map at its keyframe's true camera pose (true) or the VO's estimate: the
  /// benchmark times the maps, the VO's drift is not its business.
  bool true_pose = true;
  /// Also return the renderer's dense true depth of each keyframe as oracle frames (inverse
  /// depth 1/z, variance 1e-12: the three hypotheses coincide), in `truth`.
  bool with_truth = false;
};

struct CollectedDepth {
  std::vector<DepthFrame> vo;     ///< one per VO frame once it has a keyframe
  std::vector<DepthFrame> truth;  ///< with_truth: the same frames' true keyframe depth
  double wall_s = 0.0;            ///< rendering + VO time
};

/// Flies the VO harness and returns its depth maps as DepthFrames (NaN = no estimate).
CollectedDepth collect_vo_depth(const DepthCollectOptions& options);
/// collect_vo_depth(options).vo.
std::vector<DepthFrame> collect_vo_depth_frames(const DepthCollectOptions& options);

struct TimingSummary {
  double median_ms = 0.0, p95_ms = 0.0, max_ms = 0.0;
};

struct MapperBenchOptions {
  DepthCollectOptions collect;
  MapperOptions mapper;
  /// Box of occupied_centers() around the camera, m (the node's obstacle box for the planner).
  double query_half_xy_m = 7.0;
  double query_half_z_m = 2.0;
  /// crop_to_window() every this many frames (the node: once a second).
  int crop_every_frames = 15;
  /// Also time the oracle (true dense depth at MapperOptions::pixel_stride = truth_pixel_stride).
  bool with_truth = true;
  int truth_pixel_stride = 4;
  /// The baseline: this many of the VO frames (0 = none) also go into three plain OcTrees by
  /// three OcTree::insertPointCloud(maxrange = max_range_m) calls, as OctoMap is usually used.
  int naive_frames = 20;
};

struct MapperBenchRun {
  std::size_t frames = 0;
  int width = 0, height = 0;
  TimingSummary insert, endpoints, raycast, tree_update, crop;
  std::array<TimingSummary, kHypothesisCount> occupied_centers;
  /// Medians per frame.
  double pixels = 0.0, rays = 0.0;
  std::array<double, kHypothesisCount> unique_endpoints{}, free_voxels{}, hit_voxels{};
  /// At the end of the flight.
  std::array<std::size_t, kHypothesisCount> leaves{}, occupied_in_box{};
  std::size_t memory_bytes = 0, peak_memory_bytes = 0;
  /// Median distance from the occupied voxel centres in the final query box to the nearest
  /// true surface (trunk or ground), m: how well each map's obstacles sit on the real trees
  /// (half a voxel diagonal, ~0.17 m at 0.2 m, is the best a voxel can do).
  std::array<double, kHypothesisCount> occupied_surface_distance_m{};
  /// The three insertPointCloud() calls per frame (naive_frames of them; VO run only).
  TimingSummary naive_insert;
  std::size_t naive_frames = 0;
};

struct MapperBenchResult {
  MapperBenchRun vo;     ///< the VO's semi-dense depth maps
  MapperBenchRun truth;  ///< the oracle's dense true depth (with_truth), stride truth_pixel_stride
  double collect_wall_s = 0.0;
  /// insert() median within the 15 ms budget.
  bool vo_within_budget = false;
};

/// Integrates `frames` in order into a fresh MultiHypothesisMap and times every step; with a
/// forest, also scores the final occupied voxels against its true surfaces.
MapperBenchRun time_mapper(const std::vector<DepthFrame>& frames, const MapperBenchOptions& options,
                           const MapperOptions& mapper, const world::Forest* forest = nullptr);

/// Times three OcTree::insertPointCloud(maxrange) per frame for the first `max_frames` frames
/// (the points of each hypothesis; an infinite far depth is given as a point beyond max range).
TimingSummary time_naive_octomap(const std::vector<DepthFrame>& frames, const MapperOptions& mapper,
                                 std::size_t max_frames);

/// Collects the depth maps (not timed), then times the maps on them on the calling thread.
MapperBenchResult run_mapper_benchmark(const MapperBenchOptions& options);

inline constexpr double kInsertBudgetMs = 15.0;

}  // namespace mav::mapper::sim
