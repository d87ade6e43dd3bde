#include "octree_ops.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace mav::mapper::detail {

namespace {

constexpr int kTreeDepth = 16;
constexpr int kKeyCentre = 32768;  // OcTree's tree_max_val: the key of coordinate 0

using Corner = std::array<int, 3>;

int node_size(int depth) { return 1 << (kTreeDepth - depth); }

Corner child_corner(const Corner& lo, unsigned pos, int half) {
  return {lo[0] + ((pos & 1u) ? half : 0), lo[1] + ((pos & 2u) ? half : 0), lo[2] + ((pos & 4u) ? half : 0)};
}

bool disjoint(const Corner& lo, int size, const KeyBox& b) {
  for (int i = 0; i < 3; ++i) {
    if (lo[i] > b.hi[i] || lo[i] + size - 1 < b.lo[i]) return true;
  }
  return false;
}

bool inside(const Corner& lo, int size, const KeyBox& b) {
  for (int i = 0; i < 3; ++i) {
    if (lo[i] < b.lo[i] || lo[i] + size - 1 > b.hi[i]) return false;
  }
  return true;
}

}  // namespace

KeyBox key_box(const octomap::OcTree& tree, const Eigen::Vector3d& centre_m, const Eigen::Vector3d& half_m) {
  KeyBox b;
  const double res = tree.getResolution();
  for (int i = 0; i < 3; ++i) {
    // Voxel k has its centre at (k - 32768 + 0.5) res.
    const double lo = std::ceil((centre_m[i] - half_m[i]) / res - 0.5) + kKeyCentre;
    const double hi = std::floor((centre_m[i] + half_m[i]) / res - 0.5) + kKeyCentre;
    if (!std::isfinite(lo) || !std::isfinite(hi)) return KeyBox{};
    b.lo[i] = static_cast<int>(std::clamp(lo, 0.0, 65535.0));
    b.hi[i] = static_cast<int>(std::clamp(hi, -1.0, 65535.0));
    if (hi < 0.0 || lo > 65535.0) return KeyBox{};
  }
  return b;
}

// --- BatchUpdater ----------------------------------------------------------------------------

BatchUpdater::BatchUpdater(octomap::OcTree& tree)
    : tree_(tree), min_log_(tree.getClampingThresMinLog()), max_log_(tree.getClampingThresMaxLog()) {}

void BatchUpdater::leave_below(int depth) {
  for (int d = valid_; d > depth; --d) {
    if (d == kDepth) continue;  // a leaf voxel: already final
    octomap::OcTreeNode* node = path_[static_cast<std::size_t>(d)];
    // A pruned node where an update stopped early has no children and keeps its value.
    if (!tree_.nodeHasChildren(node)) continue;
    if (!tree_.pruneNode(node)) node->updateOccupancyChildren();
  }
  valid_ = std::min(valid_, depth);
}

void BatchUpdater::update(const octomap::OcTreeKey& key, float delta) {
  if (valid_ < 0) {
    octomap::OcTreeNode* root = tree_.getRoot();
    if (root == nullptr) {
      // An empty tree: OctoMap creates the root itself (the node API cannot).
      tree_.updateNode(key, delta, false);
      path_[0] = tree_.getRoot();
      valid_ = 0;
      prev_ = key;
      return;
    }
    path_[0] = root;
    valid_ = 0;
  } else {
    // The deepest node shared with the previous key: as many levels as leading key bits agree.
    const unsigned diff = static_cast<unsigned>((key[0] ^ prev_[0]) | (key[1] ^ prev_[1]) | (key[2] ^ prev_[2]));
    const int common = kDepth - std::bit_width(diff);
    leave_below(std::min(common, valid_));
  }
  prev_ = key;
  int d = valid_;
  octomap::OcTreeNode* node = path_[static_cast<std::size_t>(d)];
  bool node_created = false;
  for (; d < kDepth; ++d) {
    const unsigned pos = octomap::computeChildIdx(key, kDepth - 1 - d);
    bool child_created = false;
    if (!tree_.nodeChildExists(node, pos)) {
      if (!node_created && !tree_.nodeHasChildren(node)) {
        // A pruned node: no change when it is already clamped in the update's direction
        // (OctoMap's early abort); otherwise split it into 8 children with its value.
        const float v = node->getLogOdds();
        if ((delta >= 0.0f && v >= max_log_) || (delta <= 0.0f && v <= min_log_)) {
          valid_ = d;
          return;
        }
        tree_.expandNode(node);
      } else {
        tree_.createNodeChild(node, pos);
        child_created = true;
      }
    }
    node = tree_.getNodeChild(node, pos);
    node_created = child_created;
    path_[static_cast<std::size_t>(d + 1)] = node;
  }
  node->setLogOdds(std::clamp(node->getLogOdds() + delta, min_log_, max_log_));
  valid_ = kDepth;
}

void BatchUpdater::finish() {
  if (valid_ < 0) return;
  leave_below(0);
  octomap::OcTreeNode* root = path_[0];
  if (tree_.nodeHasChildren(root)) root->updateOccupancyChildren();
  valid_ = -1;
}

// --- crop ------------------------------------------------------------------------------------

namespace {

struct Cropper {
  octomap::OcTree& tree;
  const KeyBox& keep;
  std::size_t removed = 0;

  /// Makes `node` a leaf through pruneNode() (the only public way that also frees a node's child
  /// array): every child becomes a leaf of equal value, missing ones are created for the purpose.
  void collapse(octomap::OcTreeNode* node) {
    for (unsigned j = 0; j < 8; ++j) {
      if (tree.nodeChildExists(node, j)) {
        octomap::OcTreeNode* c = tree.getNodeChild(node, j);
        if (tree.nodeHasChildren(c)) collapse(c);
        c->setLogOdds(0.0f);
        ++removed;
      } else {
        tree.createNodeChild(node, j);
      }
    }
    tree.pruneNode(node);
  }

  void remove_child(octomap::OcTreeNode* parent, unsigned i) {
    octomap::OcTreeNode* c = tree.getNodeChild(parent, i);
    if (tree.nodeHasChildren(c)) collapse(c);
    tree.deleteNodeChild(parent, i);
    ++removed;
  }

  /// True when the whole node is outside and its parent is to remove it.
  bool visit(octomap::OcTreeNode* node, int depth, const Corner& lo) {
    const int size = node_size(depth);
    if (inside(lo, size, keep)) return false;
    if (disjoint(lo, size, keep)) return true;
    // Straddles the window (so it is larger than one voxel).
    if (!tree.nodeHasChildren(node)) tree.expandNode(node);
    std::array<bool, 8> drop{};
    int existing = 0, dropped = 0;
    for (unsigned i = 0; i < 8; ++i) {
      if (!tree.nodeChildExists(node, i)) continue;
      ++existing;
      drop[i] = visit(tree.getNodeChild(node, i), depth + 1, child_corner(lo, i, size / 2));
      dropped += drop[i] ? 1 : 0;
    }
    // Emptied nodes are removed by the parent in one piece (never left with an empty child array).
    if (dropped == existing) return true;
    for (unsigned i = 0; i < 8; ++i) {
      if (drop[i]) remove_child(node, i);
    }
    node->updateOccupancyChildren();
    return false;
  }
};

struct Collector {
  const octomap::OcTree& tree;
  const KeyBox& box;
  float occupied_log;
  std::vector<Eigen::Vector3f>& out;

  void emit_leaves(const Corner& lo, int size) {
    const Corner a{std::max(lo[0], box.lo[0]), std::max(lo[1], box.lo[1]), std::max(lo[2], box.lo[2])};
    const Corner b{std::min(lo[0] + size - 1, box.hi[0]), std::min(lo[1] + size - 1, box.hi[1]),
                   std::min(lo[2] + size - 1, box.hi[2])};
    for (int z = a[2]; z <= b[2]; ++z) {
      for (int y = a[1]; y <= b[1]; ++y) {
        for (int x = a[0]; x <= b[0]; ++x) {
          out.emplace_back(static_cast<float>(tree.keyToCoord(static_cast<octomap::key_type>(x))),
                           static_cast<float>(tree.keyToCoord(static_cast<octomap::key_type>(y))),
                           static_cast<float>(tree.keyToCoord(static_cast<octomap::key_type>(z))));
        }
      }
    }
  }

  void visit(const octomap::OcTreeNode* node, int depth, const Corner& lo) {
    const int size = node_size(depth);
    if (disjoint(lo, size, box)) return;
    // Inner nodes hold the max of their children: a free one has no occupied voxel below.
    if (node->getLogOdds() < occupied_log) return;
    if (!tree.nodeHasChildren(node)) {
      emit_leaves(lo, size);
      return;
    }
    for (unsigned i = 0; i < 8; ++i) {
      if (tree.nodeChildExists(node, i)) visit(tree.getNodeChild(node, i), depth + 1, child_corner(lo, i, size / 2));
    }
  }
};

}  // namespace

std::size_t crop_tree(octomap::OcTree& tree, const KeyBox& keep) {
  octomap::OcTreeNode* root = tree.getRoot();
  if (root == nullptr) return 0;
  Cropper c{tree, keep};
  if (keep.empty() || c.visit(root, 0, Corner{0, 0, 0})) {
    const std::size_t n = tree.size();
    tree.clear();
    return n;
  }
  return c.removed;
}

void collect_occupied(const octomap::OcTree& tree, const KeyBox& box, std::vector<Eigen::Vector3f>& out) {
  const octomap::OcTreeNode* root = tree.getRoot();
  if (root == nullptr || box.empty()) return;
  Collector c{tree, box, tree.getOccupancyThresLog(), out};
  c.visit(root, 0, Corner{0, 0, 0});
}

}  // namespace mav::mapper::detail
