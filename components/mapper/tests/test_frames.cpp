#include "test_frames.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

namespace mav::mapper::test {

Eigen::Isometry3d looking_along_x(const Eigen::Vector3d& p_w_m) {
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(0, -1, 0);
  R.col(1) = Eigen::Vector3d(0, 0, -1);
  R.col(2) = Eigen::Vector3d(1, 0, 0);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = p_w_m;
  return T;
}

DepthFrame empty_frame(int w, int h, double f, const Eigen::Isometry3d& T_world_cam) {
  DepthFrame d;
  d.t_ns = 1;
  d.width = w;
  d.height = h;
  d.fx_px = d.fy_px = f;
  d.cx_px = 0.5 * (w - 1);
  d.cy_px = 0.5 * (h - 1);
  d.inv_depth_per_m = cv::Mat(h, w, CV_32FC1, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  d.inv_depth_var = cv::Mat(h, w, CV_32FC1, cv::Scalar(0.0f));
  d.T_world_cam = T_world_cam;
  return d;
}

void set_pixel(DepthFrame& frame, int u, int v, double mu, double sigma) {
  frame.inv_depth_per_m.at<float>(v, u) = static_cast<float>(mu);
  frame.inv_depth_var.at<float>(v, u) = static_cast<float>(sigma * sigma);
}

VoxelMap leaf_voxels(const octomap::OcTree& tree) {
  VoxelMap out;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const octomap::OcTreeKey k = it.getKey();
    const int size = 1 << (tree.getTreeDepth() - it.getDepth());
    // getKey() of a pruned node is its centre key; its first voxel is size/2 below.
    const int base[3] = {k[0] - size / 2 * (size > 1), k[1] - size / 2 * (size > 1), k[2] - size / 2 * (size > 1)};
    for (int z = 0; z < size; ++z)
      for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) out[{base[0] + x, base[1] + y, base[2] + z}] = it->getLogOdds();
  }
  return out;
}

std::size_t occupied_count(const octomap::OcTree& tree) {
  std::size_t n = 0;
  for (const auto& [k, v] : leaf_voxels(tree)) n += v >= tree.getOccupancyThresLog() ? 1 : 0;
  return n;
}

bool inner_nodes_consistent(const octomap::OcTree& tree) {
  const std::function<bool(const octomap::OcTreeNode*)> check = [&](const octomap::OcTreeNode* n) {
    if (!tree.nodeHasChildren(n)) return true;
    float mx = -std::numeric_limits<float>::max();
    for (unsigned i = 0; i < 8; ++i) {
      if (!tree.nodeChildExists(n, i)) continue;
      const octomap::OcTreeNode* c = tree.getNodeChild(n, i);
      mx = std::max(mx, c->getLogOdds());
      if (!check(c)) return false;
    }
    return n->getLogOdds() == mx;
  };
  return tree.getRoot() == nullptr || check(tree.getRoot());
}

}  // namespace mav::mapper::test
