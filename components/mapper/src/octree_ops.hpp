#pragma once
// Operations on an octomap::OcTree that OctoMap 1.9 does not offer in a fast or leak-free form,
// written on its public node API (createNodeChild, expandNode, pruneNode, deleteNodeChild, ...).
//
// Invariant they keep and rely on: every inner node holds the largest log-odds of its children
// (what OctoMap's non-lazy updateNode and updateInnerOccupancy() maintain), so a subtree whose
// root is not occupied holds no occupied voxel.
#include <array>
#include <cstddef>
#include <vector>

#include <Eigen/Core>
#include <octomap/OcTree.h>

namespace mav::mapper::detail {

/// Axis-aligned box of leaf keys, inclusive bounds; empty when lo > hi in some axis.
struct KeyBox {
  std::array<int, 3> lo{0, 0, 0}, hi{-1, -1, -1};
  bool empty() const { return lo[0] > hi[0] || lo[1] > hi[1] || lo[2] > hi[2]; }
};

/// Keys of the leaf voxels whose centre lies in centre +- half (per axis), m.
KeyBox key_box(const octomap::OcTree& tree, const Eigen::Vector3d& centre_m, const Eigen::Vector3d& half_m);

/// Applies log-odds updates to leaf voxels given in (mostly) Morton order. Each update descends
/// only below the deepest node it shares with the previous one; a node is finished (its value set
/// to the max of its children, pruned when its 8 children are equal leaves) when the sequence
/// leaves it. The result equals OctoMap's updateNode(key, delta, lazy = false) for every key in
/// turn (clamping and early abort included); any order is correct, Morton order is fast.
class BatchUpdater {
 public:
  explicit BatchUpdater(octomap::OcTree& tree);
  void update(const octomap::OcTreeKey& key, float log_odds_delta);
  /// Finishes the nodes on the current path (call once after the last update).
  void finish();

 private:
  void leave_below(int depth);
  octomap::OcTree& tree_;
  float min_log_, max_log_;
  static constexpr int kDepth = 16;
  std::array<octomap::OcTreeNode*, kDepth + 1> path_{};
  int valid_ = -1;  // deepest valid path_ entry, -1 before the first update
  octomap::OcTreeKey prev_{0, 0, 0};
};

/// Deletes every leaf voxel whose centre is outside `keep` (pruned nodes that straddle it are
/// expanded first), frees the memory and refreshes the inner nodes on the way up. Returns the
/// number of nodes removed.
std::size_t crop_tree(octomap::OcTree& tree, const KeyBox& keep);

/// Appends the centres of the occupied leaf voxels inside `box` (pruned nodes expanded to leaf
/// resolution), in Morton order; free subtrees are skipped at their root.
void collect_occupied(const octomap::OcTree& tree, const KeyBox& box, std::vector<Eigen::Vector3f>& out);

}  // namespace mav::mapper::detail
