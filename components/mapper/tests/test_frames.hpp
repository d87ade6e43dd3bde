#pragma once
// Depth frames with known geometry for the mapper's tests, and tree comparisons.
#include <cstdint>
#include <map>
#include <tuple>

#include <octomap/OcTree.h>

#include "mav_mapper/depth_frame.hpp"

namespace mav::mapper::test {

/// Camera at p_w_m looking along world +x (camera x = world -y, y = world -z, z = world +x).
Eigen::Isometry3d looking_along_x(const Eigen::Vector3d& p_w_m);

/// A w x h frame with focal length f (principal point at the centre), no valid pixel.
DepthFrame empty_frame(int w, int h, double f, const Eigen::Isometry3d& T_world_cam);

/// Sets pixel (u, v) to inverse depth mu (1/m) with standard deviation sigma.
void set_pixel(DepthFrame& frame, int u, int v, double mu, double sigma);

/// Leaf-resolution voxels (key -> log-odds) of a tree, pruned nodes expanded.
using VoxelMap = std::map<std::tuple<int, int, int>, float>;
VoxelMap leaf_voxels(const octomap::OcTree& tree);

/// Occupied leaf-resolution voxels of a tree.
std::size_t occupied_count(const octomap::OcTree& tree);

/// True when every inner node holds the max log-odds of its children (OctoMap's invariant).
bool inner_nodes_consistent(const octomap::OcTree& tree);

}  // namespace mav::mapper::test
