#pragma once
// Three OctoMaps, one per depth hypothesis of seed Sec. IV-C (mean, near, far), updated together
// from one semi-dense depth map at a time.
//
// Not thread-safe: one thread inserts and queries (const methods may run concurrently with each
// other, never with insert(), crop_to_window() or clear()).
//
// Per map the result is OctoMap's own insertPointCloud(discretize = true, maxrange): every pixel's
// endpoint is snapped to its voxel, one ray is cast from the camera to each distinct endpoint
// voxel (computeRayKeys), the voxels it passes are updated as misses and the endpoint voxels as
// hits, a voxel hit and passed in the same frame counts as hit (occupied wins, as in OctoMap);
// an end beyond max_range_m (clipped there first) or below min_point_height_w_m (ground) clears
// its ray and marks no hit, one nearer than min_range_m is dropped.
// It gets there ~9x faster than three insertPointCloud(maxrange) calls (8.6 vs 76 ms median for
// the VO's 640x480 depth maps of the dense-forest benchmark, mapper_bench.hpp), because
// endpoints are deduplicated across pixels and across the three hypotheses (with a small sigma
// all three land in one voxel, and one ray serves them all), rays mark a dense scratch grid
// instead of hash sets, and the grid is swept in Morton order so each tree is updated in one pass
// that descends only below the last common ancestor, keeping inner nodes (max of the children,
// as OctoMap's updateInnerOccupancy() does) and pruning on the way.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <octomap/OcTree.h>

#include "mav_mapper/depth_frame.hpp"
#include "mav_mapper/hypothesis.hpp"
#include "mav_mapper/mapper_options.hpp"

namespace mav::mapper {

struct InsertStats {
  /// Pixels with a valid estimate that were looked at (after pixel_stride).
  std::size_t pixels_used = 0;
  /// Distinct endpoint voxels per hypothesis (hits, ground and max-range ends alike).
  std::array<std::size_t, kHypothesisCount> unique_endpoints{};
  /// Endpoint voxels marked occupied per hypothesis (not ground, within max range).
  std::array<std::size_t, kHypothesisCount> hit_voxels{};
  /// Endpoint voxels whose hits were too few for their range (min_hit_support_fraction): no update.
  std::array<std::size_t, kHypothesisCount> unsupported_hits{};
  /// Voxels updated as free per hypothesis.
  std::array<std::size_t, kHypothesisCount> free_voxels{};
  /// Rays cast (one per distinct endpoint voxel of any hypothesis).
  std::size_t rays_cast = 0;
  /// Wall time of the stages and of the whole insert, ms.
  double endpoints_ms = 0.0, raycast_ms = 0.0, tree_update_ms = 0.0, total_ms = 0.0;
};

class MultiHypothesisMap {
 public:
  /// Validates the options (throws config::ConfigError).
  explicit MultiHypothesisMap(const MapperOptions& options);
  ~MultiHypothesisMap();
  MultiHypothesisMap(const MultiHypothesisMap&) = delete;
  MultiHypothesisMap& operator=(const MultiHypothesisMap&) = delete;
  MultiHypothesisMap(MultiHypothesisMap&&) noexcept;
  MultiHypothesisMap& operator=(MultiHypothesisMap&&) noexcept;

  /// Integrates one depth map into all three maps (after clear() when options().memory is
  /// false). Throws std::invalid_argument with check_depth_frame()'s reason for a bad frame;
  /// the maps are unchanged then. A camera outside OctoMap's addressable cube (+-6.5 km at
  /// 0.2 m) inserts nothing.
  InsertStats insert(const DepthFrame& frame);

  /// Drops every voxel whose centre lies outside the window (options().window_half_*) around
  /// center_w_m; keeps inner nodes consistent and frees the memory.
  void crop_to_window(const Eigen::Vector3d& center_w_m);

  const octomap::OcTree& tree(Hypothesis h) const;

  /// Centres of the occupied leaf voxels whose centre lies in the box center +- (half_xy, half_xy,
  /// half_z), m, in Morton order; pruned occupied nodes are expanded to leaf resolution. Skips
  /// every subtree whose max-occupancy inner node is free, so the cost follows the occupied
  /// voxel count, not the tree size (the planner calls it at every depth map).
  std::vector<Eigen::Vector3f> occupied_centers(Hypothesis h, const Eigen::Vector3d& center_w_m, double half_xy_m,
                                                double half_z_m) const;

  /// The tree in OctoMap's binary form: the bytes of OcTree::writeBinaryData() (occupied/free
  /// per leaf, no file header) as octomap_msgs carries them; OcTree(resolution).readBinaryData()
  /// reads them back.
  std::vector<std::uint8_t> to_binary(Hypothesis h) const;
  /// Writes mean.bt, near.bt and far.bt (OcTree::writeBinaryConst files that octovis opens) into
  /// the existing directory `dir`, each through a temporary name and a rename so a reader never
  /// sees half a file. Throws std::runtime_error naming the file on failure.
  void save_bt(const std::string& dir) const;

  /// Leaf nodes of one tree (pruned nodes count once). Walks the tree: for statistics.
  std::size_t leaf_count(Hypothesis h) const;
  /// OcTree::memoryUsage() of the three trees plus the scratch grid, bytes. Walks the trees.
  std::size_t memory_bytes() const;
  /// Empties all three maps.
  void clear();

  const MapperOptions& options() const { return options_; }
  std::uint64_t frames_inserted() const { return frames_inserted_; }

 private:
  struct Scratch;
  MapperOptions options_;
  std::array<std::unique_ptr<octomap::OcTree>, kHypothesisCount> trees_;
  std::unique_ptr<Scratch> scratch_;
  std::uint64_t frames_inserted_ = 0;
};

}  // namespace mav::mapper
