// The three maps against known geometry and against OctoMap's own insertion.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../src/octree_ops.hpp"
#include "mav_mapper/multi_hypothesis_map.hpp"
#include "test_frames.hpp"

namespace mav::mapper {
namespace {

using test::empty_frame;
using test::leaf_voxels;
using test::looking_along_x;
using test::set_pixel;

// Off voxel boundaries (0.2 m grid) so that rays along x stay in one row of voxels.
const Eigen::Vector3d kCam(0.1, 0.1, 1.5);

double logit(double p) { return std::log(p / (1.0 - p)); }

/// One valid pixel at the image centre (5 x 5 image: pixel (2, 2) looks along the optical axis).
DepthFrame centre_pixel_frame(double mu, double sigma, const Eigen::Vector3d& cam = kCam) {
  DepthFrame f = empty_frame(5, 5, 5.0, looking_along_x(cam));
  set_pixel(f, 2, 2, mu, sigma);
  return f;
}

std::vector<double> occupied_x(const octomap::OcTree& t) {
  std::vector<double> xs;
  for (auto it = t.begin_leafs(); it != t.end_leafs(); ++it) {
    if (t.isNodeOccupied(*it)) xs.push_back(it.getX());
  }
  return xs;
}

TEST(MultiHypothesisMap, SingleRayLeavesFreeVoxelsAndOneOccupiedEnd) {
  MultiHypothesisMap map(MapperOptions{});
  const InsertStats st = map.insert(centre_pixel_frame(1.0 / 4.0, 1e-4));
  EXPECT_EQ(st.pixels_used, 1u);
  EXPECT_EQ(st.rays_cast, 1u);  // the three hypotheses end in one voxel: one ray
  for (Hypothesis h : kAllHypotheses) {
    const octomap::OcTree& t = map.tree(h);
    SCOPED_TRACE(hypothesis_name(h));
    EXPECT_EQ(test::occupied_count(t), 1u);
    const octomap::OcTreeNode* end = t.search(4.1, 0.1, 1.5);
    ASSERT_NE(end, nullptr);
    EXPECT_FLOAT_EQ(end->getLogOdds(), static_cast<float>(logit(0.7)));
    // Every voxel from the camera's to the one before the end is free (one miss each).
    for (double x = 0.1; x < 4.0; x += 0.2) {
      const octomap::OcTreeNode* n = t.search(x, 0.1, 1.5);
      ASSERT_NE(n, nullptr) << "x " << x;
      EXPECT_FLOAT_EQ(n->getLogOdds(), static_cast<float>(logit(0.4))) << "x " << x;
    }
    EXPECT_EQ(t.search(4.3, 0.1, 1.5), nullptr);  // behind the end: unknown
    EXPECT_EQ(leaf_voxels(t).size(), 21u);        // 20 free + 1 occupied, nothing else
    EXPECT_TRUE(test::inner_nodes_consistent(t));
  }
}

TEST(MultiHypothesisMap, PointBeyondMaxRangeClearsUpToMaxRangeOnly) {
  MultiHypothesisMap map(MapperOptions{});
  map.insert(centre_pixel_frame(1.0 / 15.0, 1e-4));
  const octomap::OcTree& t = map.tree(Hypothesis::kMean);
  EXPECT_EQ(test::occupied_count(t), 0u);
  for (double x = 0.1; x < 9.9; x += 0.2) EXPECT_NE(t.search(x, 0.1, 1.5), nullptr) << "x " << x;
  EXPECT_EQ(t.search(10.5, 0.1, 1.5), nullptr);
  EXPECT_EQ(t.search(15.1, 0.1, 1.5), nullptr);
}

TEST(MultiHypothesisMap, HypothesesLandAtInverseDepthPlusMinusSigma) {
  MultiHypothesisMap map(MapperOptions{});
  // mu 0.25, sigma 0.05: mean 4 m, near 1/0.3 = 3.33 m, far 1/0.2 = 5 m.
  map.insert(centre_pixel_frame(0.25, 0.05));
  const double expected[3] = {4.0, 1.0 / 0.3, 5.0};
  for (Hypothesis h : kAllHypotheses) {
    const std::vector<double> xs = occupied_x(map.tree(h));
    ASSERT_EQ(xs.size(), 1u) << hypothesis_name(h);
    EXPECT_NEAR(xs[0], kCam.x() + expected[index_of(h)], 0.1 + 1e-6) << hypothesis_name(h);
  }
}

TEST(MultiHypothesisMap, FarHypothesisOfUncertainPixelIsFreeOnly) {
  MultiHypothesisMap map(MapperOptions{});
  // mu - sigma <= 0: the far interpretation lies at infinity.
  map.insert(centre_pixel_frame(0.25, 0.3));
  EXPECT_EQ(occupied_x(map.tree(Hypothesis::kFar)).size(), 0u);
  EXPECT_NE(map.tree(Hypothesis::kFar).search(9.7, 0.1, 1.5), nullptr);  // free to max range
  const std::vector<double> near = occupied_x(map.tree(Hypothesis::kNear));
  ASSERT_EQ(near.size(), 1u);
  EXPECT_NEAR(near[0], kCam.x() + 1.0 / 0.55, 0.1 + 1e-6);
  EXPECT_EQ(occupied_x(map.tree(Hypothesis::kMean)).size(), 1u);
}

TEST(MultiHypothesisMap, WallIsNearerInTheNearMapAndFartherInTheFarMap) {
  MultiHypothesisMap map(MapperOptions{});
  DepthFrame f = empty_frame(64, 48, 40.0, looking_along_x(kCam));
  for (int v = 0; v < 48; ++v)
    for (int u = 0; u < 64; ++u) set_pixel(f, u, v, 0.25, 0.02);  // a wall at 4 m
  map.insert(f);
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  const double mean_x = median(occupied_x(map.tree(Hypothesis::kMean)));
  const double near_x = median(occupied_x(map.tree(Hypothesis::kNear)));
  const double far_x = median(occupied_x(map.tree(Hypothesis::kFar)));
  EXPECT_NEAR(mean_x, kCam.x() + 4.0, 0.2);
  EXPECT_NEAR(near_x, kCam.x() + 1.0 / 0.27, 0.2);
  EXPECT_NEAR(far_x, kCam.x() + 1.0 / 0.23, 0.2);
  EXPECT_LT(near_x, mean_x);
  EXPECT_GT(far_x, mean_x);
}

TEST(MultiHypothesisMap, OccupiedWinsOverFreeWithinOneFrame) {
  MapperOptions o;
  o.min_hit_support_fraction = 0.0;  // one pixel is a hit here (OctoMap's rule)
  MultiHypothesisMap map(o);
  // Two neighbouring pixels 1 mrad apart: the far one's ray passes the near one's end voxel.
  DepthFrame f = empty_frame(5, 5, 1000.0, looking_along_x(kCam));
  set_pixel(f, 2, 2, 1.0 / 4.0, 1e-5);
  set_pixel(f, 3, 2, 1.0 / 8.0, 1e-5);
  map.insert(f);
  const octomap::OcTreeNode* n = map.tree(Hypothesis::kMean).search(4.1, 0.1, 1.5);
  ASSERT_NE(n, nullptr);
  EXPECT_FLOAT_EQ(n->getLogOdds(), static_cast<float>(logit(0.7)));  // a hit, not hit + miss
}

TEST(MultiHypothesisMap, AFewPixelsEndingNearTheCameraAreNoObstacle) {
  // fx 400 px, 0.2 m voxels: a voxel 0.7 m away spans ~(400 * 0.2 / 0.7)^2 = 13 000 pixels; the
  // default fraction 0.01 asks for 131 of them, a voxel 9 m away for 1.
  MultiHypothesisMap map(MapperOptions{});
  DepthFrame f = empty_frame(640, 480, 400.0, looking_along_x(kCam));
  for (int u = 300; u < 305; ++u) set_pixel(f, u, 240, 1.0 / 0.7, 1e-6);  // 5 outliers at 0.7 m
  set_pixel(f, 330, 250, 1.0 / 9.0, 1e-6);                                  // one pixel at 9 m
  const InsertStats st = map.insert(f);
  EXPECT_GE(st.unsupported_hits[0], 1u);
  const octomap::OcTree& t = map.tree(Hypothesis::kMean);
  std::size_t occupied_near = 0, occupied_far = 0;
  for (auto it = t.begin_leafs(); it != t.end_leafs(); ++it) {
    if (!t.isNodeOccupied(*it)) continue;
    (it.getX() - kCam.x() < 2.0 ? occupied_near : occupied_far) += 1;
  }
  EXPECT_EQ(occupied_near, 0u);
  EXPECT_EQ(occupied_far, 1u);
  // A real surface at 0.7 m fills its voxels with pixels: occupied.
  DepthFrame wall = empty_frame(640, 480, 400.0, looking_along_x(kCam));
  for (int v = 200; v < 280; ++v)
    for (int u = 280; u < 360; ++u) set_pixel(wall, u, v, 1.0 / 0.7, 1e-6);
  map.insert(wall);
  occupied_near = 0;
  for (auto it = t.begin_leafs(); it != t.end_leafs(); ++it)
    if (t.isNodeOccupied(*it) && it.getX() - kCam.x() < 2.0) ++occupied_near;
  EXPECT_GE(occupied_near, 1u);
}

TEST(MultiHypothesisMap, RepeatedFramesRaiseOccupancyUpToTheClamp) {
  MultiHypothesisMap map(MapperOptions{});
  const DepthFrame f = centre_pixel_frame(1.0 / 4.0, 1e-4);
  float previous = 0.0f;
  for (int i = 1; i <= 6; ++i) {
    map.insert(f);
    const float l = map.tree(Hypothesis::kMean).search(4.1, 0.1, 1.5)->getLogOdds();
    EXPECT_NEAR(l, std::min(i * logit(0.7), logit(0.971)), 1e-5);
    EXPECT_GE(l, previous);
    previous = l;
    const float free_l = map.tree(Hypothesis::kMean).search(2.1, 0.1, 1.5)->getLogOdds();
    EXPECT_NEAR(free_l, std::max(i * logit(0.4), logit(0.1192)), 1e-5);
  }
}

TEST(MultiHypothesisMap, GroundEndpointsClearButAreNotObstacles) {
  MultiHypothesisMap map(MapperOptions{});
  // A pixel looking down at 45 deg, depth 1.5 m: its end is at z = 0 (< 0.25 m).
  DepthFrame f = empty_frame(5, 5, 2.0, looking_along_x(kCam));
  set_pixel(f, 2, 4, 1.0 / 1.45, 1e-4);
  map.insert(f);
  EXPECT_EQ(test::occupied_count(map.tree(Hypothesis::kMean)), 0u);
  EXPECT_GT(leaf_voxels(map.tree(Hypothesis::kMean)).size(), 3u);
}

TEST(MultiHypothesisMap, WithoutMemoryOnlyTheLatestFrameRemains) {
  MapperOptions o;
  o.memory = false;
  MultiHypothesisMap reactive(o);
  reactive.insert(centre_pixel_frame(1.0 / 4.0, 1e-4));
  reactive.insert(centre_pixel_frame(1.0 / 6.0, 1e-4, kCam + Eigen::Vector3d(0, 1.0, 0)));
  MultiHypothesisMap latest_only(o);
  latest_only.insert(centre_pixel_frame(1.0 / 6.0, 1e-4, kCam + Eigen::Vector3d(0, 1.0, 0)));
  for (Hypothesis h : kAllHypotheses) EXPECT_EQ(leaf_voxels(reactive.tree(h)), leaf_voxels(latest_only.tree(h)));
  EXPECT_EQ(reactive.tree(Hypothesis::kMean).search(4.1, 0.1, 1.5), nullptr);
}

// --- Against OctoMap's own insertion --------------------------------------------------------

/// A seeded semi-dense frame: trunk-like depth bands in 1.5-9 m, ~30 % of the pixels valid.
DepthFrame random_frame(std::uint32_t seed, const Eigen::Isometry3d& T) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> depth(1.5, 9.0), rel_sigma(0.01, 0.15), unit(0.0, 1.0);
  DepthFrame f = empty_frame(80, 60, 50.0, T);
  std::vector<double> column_depth(80);
  for (double& d : column_depth) d = depth(rng);
  for (int v = 0; v < 60; ++v)
    for (int u = 0; u < 80; ++u) {
      if (unit(rng) > 0.3) continue;
      const double mu = 1.0 / column_depth[static_cast<std::size_t>(u)];
      set_pixel(f, u, v, mu, rel_sigma(rng) * mu);
    }
  return f;
}

/// What OctoMap's insertPointCloud(discretize, maxrange) makes of one hypothesis of the frames
/// (all endpoints within range and above the ground, so clipping plays no part).
octomap::OcTree reference_tree(const std::vector<DepthFrame>& frames, Hypothesis h, const MapperOptions& o) {
  octomap::OcTree t(o.resolution_m);
  t.setProbHit(o.prob_hit);
  t.setProbMiss(o.prob_miss);
  t.setClampingThresMin(o.clamping_min);
  t.setClampingThresMax(o.clamping_max);
  for (const DepthFrame& f : frames) {
    octomap::Pointcloud cloud;
    for (int v = 0; v < f.height; ++v)
      for (int u = 0; u < f.width; ++u) {
        const float mu = f.inv_depth_per_m.at<float>(v, u);
        if (!(mu > 0.0f)) continue;
        const double s = std::sqrt(static_cast<double>(f.inv_depth_var.at<float>(v, u)));
        const double z = h == Hypothesis::kMean ? 1.0 / mu : h == Hypothesis::kNear ? 1.0 / (mu + s) : 1.0 / (mu - s);
        const Eigen::Vector3d p = f.T_world_cam * (z * Eigen::Vector3d((u - f.cx_px) / f.fx_px, (v - f.cy_px) / f.fy_px, 1.0));
        cloud.push_back(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
      }
    const Eigen::Vector3d c = f.T_world_cam.translation();
    t.insertPointCloud(cloud, octomap::point3d(static_cast<float>(c.x()), static_cast<float>(c.y()), static_cast<float>(c.z())),
                       o.max_range_m, /*lazy_eval=*/false, /*discretize=*/true);
  }
  return t;
}

TEST(MultiHypothesisMap, EqualsOctomapInsertPointCloudPerHypothesis) {
  MapperOptions o;
  o.min_point_height_w_m = -100.0;  // no ground in this comparison
  o.max_range_m = 50.0;             // nor clipping
  o.resolution_m = 0.5;
  o.min_hit_support_fraction = 0.0;  // OctoMap's own rule: every endpoint a hit
  MultiHypothesisMap map(o);
  std::vector<DepthFrame> frames;
  for (std::uint32_t i = 0; i < 4; ++i) {
    Eigen::Isometry3d T = looking_along_x(Eigen::Vector3d(0.37 * i, 0.13 * i, 1.5 + 0.05 * i));
    T.linear() = Eigen::AngleAxisd(0.1 * i, Eigen::Vector3d::UnitZ()).toRotationMatrix() * T.linear();
    frames.push_back(random_frame(100 + i, T));
    map.insert(frames.back());
  }
  for (Hypothesis h : kAllHypotheses) {
    SCOPED_TRACE(hypothesis_name(h));
    const octomap::OcTree ref = reference_tree(frames, h, o);
    const test::VoxelMap a = leaf_voxels(map.tree(h)), b = leaf_voxels(ref);
    ASSERT_EQ(a.size(), b.size());
    std::size_t differ = 0;
    for (const auto& [k, v] : b) {
      const auto it = a.find(k);
      if (it == a.end() || std::abs(it->second - v) > 1e-5f) ++differ;
    }
    EXPECT_EQ(differ, 0u);
    EXPECT_TRUE(test::inner_nodes_consistent(map.tree(h)));
  }
}

TEST(BatchUpdater, MatchesOctomapUpdateNodeInAnyOrder) {
  octomap::OcTree mine(0.2), ref(0.2);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> coord(32760, 32775);
  std::bernoulli_distribution hit(0.3);
  for (int round = 0; round < 20; ++round) {
    detail::BatchUpdater up(mine);
    for (int i = 0; i < 300; ++i) {
      const octomap::OcTreeKey k(static_cast<octomap::key_type>(coord(rng)), static_cast<octomap::key_type>(coord(rng)),
                                 static_cast<octomap::key_type>(coord(rng)));
      const float d = hit(rng) ? mine.getProbHitLog() : mine.getProbMissLog();
      up.update(k, d);
      ref.updateNode(k, d, false);
    }
    up.finish();
    ASSERT_EQ(leaf_voxels(mine), leaf_voxels(ref)) << "round " << round;
    ASSERT_TRUE(test::inner_nodes_consistent(mine));
  }
  // Pruned where OctoMap's non-lazy updates prune: the same node count.
  EXPECT_EQ(mine.size(), ref.size());
}

// --- Window, memory, queries -----------------------------------------------------------------

TEST(MultiHypothesisMap, CropDropsVoxelsOutsideAndKeepsThoseInside) {
  MapperOptions o;
  o.window_half_xy_m = 2.0;
  o.window_half_z_m = 1.0;
  MultiHypothesisMap map(o);
  DepthFrame f = empty_frame(64, 48, 40.0, looking_along_x(kCam));
  for (int v = 0; v < 48; ++v)
    for (int u = 0; u < 64; ++u) set_pixel(f, u, v, 0.25, 0.02);
  for (int i = 0; i < 6; ++i) map.insert(f);  // saturated free space: pruned nodes to split
  const Eigen::Vector3d centre(3.0, 0.5, 1.2);
  std::vector<test::VoxelMap> before;
  for (Hypothesis h : kAllHypotheses) before.push_back(leaf_voxels(map.tree(h)));
  map.crop_to_window(centre);
  for (Hypothesis h : kAllHypotheses) {
    SCOPED_TRACE(hypothesis_name(h));
    const octomap::OcTree& t = map.tree(h);
    const test::VoxelMap after = leaf_voxels(t);
    test::VoxelMap expected;
    for (const auto& [k, v] : before[static_cast<std::size_t>(index_of(h))]) {
      const Eigen::Vector3d c(t.keyToCoord(static_cast<octomap::key_type>(std::get<0>(k))),
                              t.keyToCoord(static_cast<octomap::key_type>(std::get<1>(k))),
                              t.keyToCoord(static_cast<octomap::key_type>(std::get<2>(k))));
      if (std::abs(c.x() - centre.x()) <= 2.0 && std::abs(c.y() - centre.y()) <= 2.0 && std::abs(c.z() - centre.z()) <= 1.0)
        expected.emplace(k, v);
    }
    EXPECT_GT(expected.size(), 100u);
    EXPECT_LT(expected.size(), before[static_cast<std::size_t>(index_of(h))].size());
    EXPECT_EQ(after, expected);
    EXPECT_TRUE(test::inner_nodes_consistent(t));
    // The node count is the tree's own (no node lost track of): a fresh count agrees.
    std::size_t nodes = 0;
    for (auto it = t.begin_tree(); it != t.end_tree(); ++it) ++nodes;
    EXPECT_EQ(nodes, t.size());
  }
  map.crop_to_window(Eigen::Vector3d(500.0, 0.0, 0.0));  // nothing left
  for (Hypothesis h : kAllHypotheses) EXPECT_EQ(map.leaf_count(h), 0u);
}

TEST(MultiHypothesisMap, MemoryStaysBoundedOnALongFlightWithCropping) {
  MultiHypothesisMap map(MapperOptions{});
  std::size_t peak_early = 0, peak_late = 0, mem_early = 0, mem_late = 0;
  for (int i = 0; i < 160; ++i) {
    const Eigen::Vector3d cam(0.5 * i + 0.05, 0.05, 1.5);
    map.insert(random_frame(static_cast<std::uint32_t>(i), looking_along_x(cam)));
    map.crop_to_window(cam);
    if (i % 8 != 0) continue;  // counting walks the trees
    const std::size_t leaves = map.leaf_count(Hypothesis::kMean);
    if (i >= 40 && i < 80) {
      peak_early = std::max(peak_early, leaves);
      mem_early = std::max(mem_early, map.memory_bytes());
    }
    if (i >= 120) {
      peak_late = std::max(peak_late, leaves);
      mem_late = std::max(mem_late, map.memory_bytes());
    }
  }
  EXPECT_GT(peak_early, 1000u);
  EXPECT_LT(peak_late, peak_early * 13 / 10);  // steady state, not growth with distance (80 m flown)
  EXPECT_LT(mem_late, mem_early * 13 / 10);
  // Nothing outside the window survives.
  const octomap::OcTree& t = map.tree(Hypothesis::kMean);
  for (auto it = t.begin_leafs(); it != t.end_leafs(); ++it) {
    ASSERT_LE(std::abs(it.getX() - (0.5 * 159 + 0.05)), 15.0 + it.getSize());
  }
}

TEST(MultiHypothesisMap, OccupiedCentersMatchABruteForceScan) {
  MultiHypothesisMap map(MapperOptions{});
  for (std::uint32_t i = 0; i < 5; ++i) map.insert(random_frame(i, looking_along_x(kCam + Eigen::Vector3d(0.3 * i, 0, 0))));
  const Eigen::Vector3d c(5.05, 0.55, 1.03);  // box faces off voxel centres
  for (Hypothesis h : kAllHypotheses) {
    const octomap::OcTree& t = map.tree(h);
    std::vector<Eigen::Vector3f> got = map.occupied_centers(h, c, 3.0, 1.0);
    std::size_t expected = 0;
    for (const auto& [k, v] : leaf_voxels(t)) {
      if (v < t.getOccupancyThresLog()) continue;
      const double x = t.keyToCoord(static_cast<octomap::key_type>(std::get<0>(k)));
      const double y = t.keyToCoord(static_cast<octomap::key_type>(std::get<1>(k)));
      const double z = t.keyToCoord(static_cast<octomap::key_type>(std::get<2>(k)));
      expected += std::abs(x - c.x()) <= 3.0 && std::abs(y - c.y()) <= 3.0 && std::abs(z - c.z()) <= 1.0;
    }
    EXPECT_GT(expected, 10u);
    EXPECT_EQ(got.size(), expected);
    for (const Eigen::Vector3f& p : got) {
      const octomap::OcTreeNode* n = t.search(p.x(), p.y(), p.z());
      ASSERT_NE(n, nullptr);
      EXPECT_TRUE(t.isNodeOccupied(n));
      EXPECT_LE(std::abs(p.x() - c.x()), 3.0 + 1e-4);
      EXPECT_LE(std::abs(p.z() - c.z()), 1.0 + 1e-4);
    }
  }
  EXPECT_TRUE(map.occupied_centers(Hypothesis::kMean, Eigen::Vector3d(500, 0, 0), 3.0, 1.0).empty());
}

TEST(MultiHypothesisMap, BadFramesAreRefusedWithTheReasonAndChangeNothing) {
  MultiHypothesisMap map(MapperOptions{});
  DepthFrame f = centre_pixel_frame(0.25, 1e-4);
  f.T_world_cam.translation().x() = std::nan("");
  try {
    map.insert(f);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("T_world_cam"), std::string::npos) << e.what();
  }
  EXPECT_EQ(map.leaf_count(Hypothesis::kMean), 0u);
}

}  // namespace
}  // namespace mav::mapper
