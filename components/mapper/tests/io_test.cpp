// Input checks, options, and the trees' binary forms.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "mav_mapper/multi_hypothesis_map.hpp"
#include "test_frames.hpp"

namespace mav::mapper {
namespace {

using test::empty_frame;
using test::looking_along_x;

DepthFrame good_frame() {
  DepthFrame f = empty_frame(64, 48, 40.0, looking_along_x(Eigen::Vector3d(0.1, 0.1, 1.5)));
  for (int v = 0; v < 48; ++v)
    for (int u = 0; u < 64; ++u) test::set_pixel(f, u, v, 1.0 / (3.0 + 0.05 * u), 0.01);
  return f;
}

::testing::AssertionResult refused_with(const DepthFrame& f, const std::string& part, int w = 0, int h = 0) {
  const std::string why = check_depth_frame(f, w, h);
  if (why.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "reason '" << why << "' lacks '" << part << "'";
}

TEST(CheckDepthFrame, AcceptsAGoodFrame) {
  EXPECT_EQ(check_depth_frame(good_frame()), "");
  EXPECT_EQ(check_depth_frame(good_frame(), 64, 48), "");
}

TEST(CheckDepthFrame, RefusesWrongSizesTypesIntrinsicsAndPoses) {
  EXPECT_TRUE(refused_with(good_frame(), "differs from the camera's 640x480", 640, 480));
  DepthFrame f = good_frame();
  f.width = 0;
  EXPECT_TRUE(refused_with(f, "not positive"));
  f = good_frame();
  f.inv_depth_var = cv::Mat(48, 64, CV_64FC1, cv::Scalar(0.0));
  EXPECT_TRUE(refused_with(f, "inv_depth_var is not CV_32FC1"));
  f = good_frame();
  f.inv_depth_per_m = cv::Mat(24, 32, CV_32FC1, cv::Scalar(0.0f));
  EXPECT_TRUE(refused_with(f, "inv_depth_per_m is 32x24, the frame 64x48"));
  f = good_frame();
  f.inv_depth_per_m = cv::Mat();
  EXPECT_TRUE(refused_with(f, "inv_depth_per_m is empty"));
  f = good_frame();
  f.fx_px = -40.0;
  EXPECT_TRUE(refused_with(f, "focal lengths"));
  f = good_frame();
  f.fy_px = std::nan("");
  EXPECT_TRUE(refused_with(f, "focal lengths"));
  f = good_frame();
  f.cx_px = -1.0;
  EXPECT_TRUE(refused_with(f, "principal point"));
  f = good_frame();
  f.T_world_cam.translation().y() = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(refused_with(f, "T_world_cam is not finite"));
  f = good_frame();
  f.T_world_cam.linear() *= 2.0;
  EXPECT_TRUE(refused_with(f, "not a rotation"));
  f = good_frame();
  f.T_world_cam.linear().col(0) *= -1.0;  // a reflection
  EXPECT_TRUE(refused_with(f, "not a rotation"));
}

// --- Options ---------------------------------------------------------------------------------

::testing::AssertionResult throws_naming(const MapperOptions& o, const std::string& key, const std::string& range) {
  try {
    o.validate();
  } catch (const config::ConfigError& e) {
    const std::string w = e.what();
    if (e.key() == key && w.find(range) != std::string::npos) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "message '" << w << "'";
  }
  return ::testing::AssertionFailure() << "accepted";
}

TEST(MapperOptions, DefaultsAreValid) {
  EXPECT_NO_THROW(MapperOptions{}.validate());
  const MapperOptions o;
  EXPECT_DOUBLE_EQ(o.resolution_m, 0.2);
  EXPECT_DOUBLE_EQ(o.max_range_m, 10.0);
  EXPECT_TRUE(o.memory);
}

TEST(MapperOptions, OutOfRangeValuesAreRefusedNamingKeyAndRange) {
  MapperOptions o;
  o.resolution_m = 0.0;
  EXPECT_TRUE(throws_naming(o, "resolution_m", "[0.01, 5]"));
  o = {};
  o.prob_hit = 0.5;
  EXPECT_TRUE(throws_naming(o, "prob_hit", "(0.5, 0.999]"));
  o = {};
  o.prob_miss = 0.5;
  EXPECT_TRUE(throws_naming(o, "prob_miss", "[0.001, 0.5)"));
  o = {};
  o.clamping_min = 0.6;
  EXPECT_TRUE(throws_naming(o, "clamping_min", "[0.001, 0.5]"));
  o = {};
  o.clamping_max = 1.0;
  EXPECT_TRUE(throws_naming(o, "clamping_max", "[0.5, 0.999]"));
  o = {};
  o.clamping_min = 0.5;
  o.clamping_max = 0.5;
  EXPECT_TRUE(throws_naming(o, "clamping_min", "below clamping_max"));
  o = {};
  o.max_range_m = std::nan("");
  EXPECT_TRUE(throws_naming(o, "max_range_m", "[0.5, 100]"));
  o = {};
  o.min_range_m = 12.0;
  EXPECT_TRUE(throws_naming(o, "min_range_m", "below max_range_m (10)"));
  o = {};
  o.resolution_m = 0.05;
  EXPECT_TRUE(throws_naming(o, "max_range_m", "at most 120 voxels"));
  o = {};
  o.pixel_stride = 0;
  EXPECT_TRUE(throws_naming(o, "pixel_stride", "[1, 64]"));
  o = {};
  o.window_half_z_m = -1.0;
  EXPECT_TRUE(throws_naming(o, "window_half_z_m", "[0.5, 1000]"));
  o = {};
  o.min_point_height_w_m = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(throws_naming(o, "min_point_height_w_m", "[-1000, 1000]"));
  o = {};
  o.resolution_m = 0.0;
  EXPECT_THROW(MultiHypothesisMap{o}, config::ConfigError);
}

TEST(MapperOptions, FromConfigRoundTrip) {
  const config::Node n = config::Node::from_string(
      "resolution_m: 0.25\nprob_hit: 0.8\nprob_miss: 0.3\nclamping_min: 0.2\nclamping_max: 0.9\n"
      "max_range_m: 8\nmin_range_m: 0.5\npixel_stride: 4\nmin_point_height_w_m: 0.1\n"
      "window_half_xy_m: 12\nwindow_half_z_m: 3\nmemory: false\n",
      "mapper.yaml");
  const MapperOptions o = MapperOptions::from_config(n);
  EXPECT_DOUBLE_EQ(o.resolution_m, 0.25);
  EXPECT_DOUBLE_EQ(o.prob_hit, 0.8);
  EXPECT_DOUBLE_EQ(o.prob_miss, 0.3);
  EXPECT_DOUBLE_EQ(o.clamping_min, 0.2);
  EXPECT_DOUBLE_EQ(o.clamping_max, 0.9);
  EXPECT_DOUBLE_EQ(o.max_range_m, 8.0);
  EXPECT_DOUBLE_EQ(o.min_range_m, 0.5);
  EXPECT_EQ(o.pixel_stride, 4);
  EXPECT_DOUBLE_EQ(o.min_point_height_w_m, 0.1);
  EXPECT_DOUBLE_EQ(o.window_half_xy_m, 12.0);
  EXPECT_DOUBLE_EQ(o.window_half_z_m, 3.0);
  EXPECT_FALSE(o.memory);
  // Absent keys keep the defaults; a null node is all defaults.
  const MapperOptions d = MapperOptions::from_config(config::Node::from_string("memory: true\n", "m.yaml"));
  EXPECT_DOUBLE_EQ(d.resolution_m, MapperOptions{}.resolution_m);
  EXPECT_DOUBLE_EQ(MapperOptions::from_config(config::Node()).max_range_m, 10.0);
}

TEST(MapperOptions, FromConfigRefusesTyposRangesAndConflicts) {
  auto message = [](const std::string& yaml) {
    try {
      MapperOptions::from_config(config::Node::from_string(yaml, "mapper.yaml"));
    } catch (const config::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message("resolution: 0.2\n").find("resolution"), std::string::npos);
  const std::string range = message("prob_hit: 1.5\n");
  EXPECT_NE(range.find("mapper.yaml"), std::string::npos) << range;
  EXPECT_NE(range.find("prob_hit"), std::string::npos) << range;
  const std::string cross = message("min_range_m: 9\nmax_range_m: 5\n");
  EXPECT_NE(cross.find("mapper.yaml: key 'min_range_m': expected below max_range_m (5), got 9"), std::string::npos)
      << cross;
  EXPECT_NE(message("prob_miss: 0.5\n").find("[0.001, 0.5)"), std::string::npos);
}

TEST(Hypothesis, NamesMatchTheFileStems) {
  EXPECT_STREQ(hypothesis_name(Hypothesis::kMean), "mean");
  EXPECT_STREQ(hypothesis_name(Hypothesis::kNear), "near");
  EXPECT_STREQ(hypothesis_name(Hypothesis::kFar), "far");
  EXPECT_EQ(kHypothesisCount, 3);
}

// --- Binary forms ----------------------------------------------------------------------------

std::vector<std::tuple<int, int, int>> occupied_keys(const octomap::OcTree& t) {
  std::vector<std::tuple<int, int, int>> out;
  for (const auto& [k, v] : test::leaf_voxels(t)) {
    if (v >= t.getOccupancyThresLog()) out.push_back(k);
  }
  return out;
}

TEST(MultiHypothesisMap, BinaryReadsBackToTheSameOccupiedLeaves) {
  MultiHypothesisMap map(MapperOptions{});
  map.insert(good_frame());
  for (Hypothesis h : kAllHypotheses) {
    const std::vector<std::uint8_t> bytes = map.to_binary(h);
    ASSERT_FALSE(bytes.empty());
    octomap::OcTree back(map.options().resolution_m);
    std::istringstream in(std::string(bytes.begin(), bytes.end()), std::ios::binary);
    back.readBinaryData(in);
    EXPECT_FALSE(occupied_keys(map.tree(h)).empty());
    EXPECT_EQ(occupied_keys(back), occupied_keys(map.tree(h))) << hypothesis_name(h);
    EXPECT_EQ(test::leaf_voxels(back).size(), test::leaf_voxels(map.tree(h)).size());
  }
  EXPECT_TRUE(MultiHypothesisMap(MapperOptions{}).to_binary(Hypothesis::kMean).empty());
}

TEST(MultiHypothesisMap, SaveBtWritesThreeFilesOctomapReads) {
  MultiHypothesisMap map(MapperOptions{});
  map.insert(good_frame());
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("mav_mapper_io_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  map.save_bt(dir.string());
  for (Hypothesis h : kAllHypotheses) {
    const std::filesystem::path p = dir / (std::string(hypothesis_name(h)) + ".bt");
    ASSERT_TRUE(std::filesystem::exists(p)) << p;
    octomap::OcTree back(0.1);
    ASSERT_TRUE(back.readBinary(p.string())) << p;
    EXPECT_DOUBLE_EQ(back.getResolution(), 0.2);
    EXPECT_EQ(occupied_keys(back), occupied_keys(map.tree(h)));
  }
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(files, 3u);  // no temporary left behind
  map.save_bt(dir.string());  // overwrites in place
  std::filesystem::remove_all(dir);
  EXPECT_THROW(map.save_bt("/proc/no_such_dir/maps"), std::runtime_error);
}

TEST(MultiHypothesisMap, StatsAndMemoryAreReported) {
  MultiHypothesisMap map(MapperOptions{});
  const InsertStats st = map.insert(good_frame());
  EXPECT_EQ(st.pixels_used, 64u * 48u);
  for (int h = 0; h < 3; ++h) {
    EXPECT_GT(st.unique_endpoints[static_cast<std::size_t>(h)], 10u);
    EXPECT_LT(st.unique_endpoints[static_cast<std::size_t>(h)], st.pixels_used);  // deduplicated
    EXPECT_GT(st.free_voxels[static_cast<std::size_t>(h)], st.hit_voxels[static_cast<std::size_t>(h)]);
  }
  EXPECT_GT(st.rays_cast, 10u);
  EXPECT_GT(map.memory_bytes(), 0u);
  EXPECT_GT(map.leaf_count(Hypothesis::kMean), 0u);
  EXPECT_EQ(map.frames_inserted(), 1u);
  map.clear();
  EXPECT_EQ(map.leaf_count(Hypothesis::kMean), 0u);
}

}  // namespace
}  // namespace mav::mapper
