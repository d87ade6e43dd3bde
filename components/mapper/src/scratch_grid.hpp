#pragma once
// A dense byte per voxel around the camera, for one depth map's ray casting: rays mark it
// instead of hash sets (an OR into a byte instead of a hash insert), and sweeping it visits the
// marked voxels in Morton order, the order in which an octree is best updated.
//
// The grid is toroidal: a voxel key k lands in cell morton(k mod side), side a power of two
// larger than the span of any ray (2 max_range + margin), so every key within side/2 of the
// centre has its own cell and no clearing or shifting is needed when the camera moves. Within
// each side-aligned block of the world the sweep order is OctoMap's own child order (x bit 0,
// y bit 1, z bit 2 at every level), so the octree below that block's node is visited
// depth-first, each subtree once.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include <octomap/OcTreeKey.h>

namespace mav::mapper::detail {

class ScratchGrid {
 public:
  /// A grid for keys up to `half_extent_voxels` from the centre in every axis.
  explicit ScratchGrid(int half_extent_voxels);

  /// Keys within [centre - side/2, centre + side/2) are addressable after this.
  void recentre(const octomap::OcTreeKey& centre);
  bool contains(const octomap::OcTreeKey& k) const {
    for (int i = 0; i < 3; ++i) {
      if (static_cast<std::uint16_t>(k[i] - lo_[i]) >= side_) return false;
    }
    return true;
  }
  std::uint32_t index(const octomap::OcTreeKey& k) const {
    return spread_[k[0] & mask_] | (spread_[k[1] & mask_] << 1) | (spread_[k[2] & mask_] << 2);
  }
  std::uint8_t& operator[](std::uint32_t i) { return cells_[i]; }
  /// The key of cell i (which must be in the current window).
  octomap::OcTreeKey key_of(std::uint32_t i) const;

  /// Calls f(key, value) for every non-zero cell in index (Morton) order and zeroes it.
  template <typename F>
  void sweep(F&& f) {
    const std::size_t words = cells_.size() / 8;
    std::uint8_t* c = cells_.data();
    for (std::size_t j = 0; j < words; ++j, c += 8) {
      std::uint64_t word;
      std::memcpy(&word, c, 8);  // eight cells at once: most of the grid is empty
      if (word == 0) continue;
      const auto base = static_cast<std::uint32_t>(j * 8);
      for (std::uint32_t b = 0; b < 8; ++b) {
        if (c[b] != 0) f(key_of(base + b), c[b]);
      }
      std::memset(c, 0, 8);
    }
  }

  int side() const { return side_; }
  std::size_t bytes() const { return cells_.size(); }

 private:
  int side_ = 0;
  std::uint16_t mask_ = 0;
  octomap::OcTreeKey lo_{0, 0, 0};
  std::vector<std::uint32_t> spread_;  // bit i of x moved to bit 3i
  std::vector<std::uint8_t> cells_;    // side^3 cells, a multiple of 8
};

}  // namespace mav::mapper::detail
