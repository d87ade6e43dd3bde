#include "scratch_grid.hpp"

#include <stdexcept>
#include <string>

namespace mav::mapper::detail {

namespace {

/// Every third bit of x (bits 0, 3, 6, ...) packed into bits 0, 1, 2, ...: the inverse of the
/// spread table, for indices of up to 30 bits.
std::uint32_t compact_every_third_bit(std::uint32_t x) {
  x &= 0x09249249u;
  x = (x ^ (x >> 2)) & 0x030c30c3u;
  x = (x ^ (x >> 4)) & 0x0300f00fu;
  x = (x ^ (x >> 8)) & 0xff0000ffu;
  x = (x ^ (x >> 16)) & 0x000003ffu;
  return x;
}

}  // namespace

ScratchGrid::ScratchGrid(int half_extent_voxels) {
  if (half_extent_voxels < 1 || half_extent_voxels > 500) {
    throw std::invalid_argument("ScratchGrid: half extent " + std::to_string(half_extent_voxels) +
                                " voxels, expected [1, 500]");
  }
  side_ = 8;
  while (side_ < 2 * half_extent_voxels + 2) side_ *= 2;
  mask_ = static_cast<std::uint16_t>(side_ - 1);
  spread_.resize(static_cast<std::size_t>(side_));
  for (int x = 0; x < side_; ++x) {
    std::uint32_t s = 0;
    for (int b = 0; (1 << b) < side_; ++b) {
      if (x & (1 << b)) s |= 1u << (3 * b);
    }
    spread_[static_cast<std::size_t>(x)] = s;
  }
  cells_.assign(static_cast<std::size_t>(side_) * side_ * side_, 0);
}

void ScratchGrid::recentre(const octomap::OcTreeKey& centre) {
  for (int i = 0; i < 3; ++i) lo_[i] = static_cast<octomap::key_type>(centre[i] - side_ / 2);
}

octomap::OcTreeKey ScratchGrid::key_of(std::uint32_t i) const {
  octomap::OcTreeKey k;
  for (int a = 0; a < 3; ++a) {
    const auto low = static_cast<std::uint16_t>(compact_every_third_bit(i >> a));
    k[a] = static_cast<octomap::key_type>(lo_[a] + ((low - lo_[a]) & mask_));
  }
  return k;
}

}  // namespace mav::mapper::detail
