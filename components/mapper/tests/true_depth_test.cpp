// The oracle's true depth as inverse depth + variance: known answers, and where its three
// hypotheses land in the maps.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mav_mapper/multi_hypothesis_map.hpp"
#include "mav_mapper/true_depth.hpp"
#include "test_frames.hpp"

namespace mav::mapper {
namespace {

const Eigen::Vector3d kCam(0.1, 0.1, 1.5);

TEST(TrueDepth, InverseDepthAndRelativeSigmaKnownAnswers) {
  cv::Mat z(1, 5, CV_32FC1);
  z.at<float>(0, 0) = 4.0f;
  z.at<float>(0, 1) = 2.0f;
  z.at<float>(0, 2) = std::numeric_limits<float>::quiet_NaN();
  z.at<float>(0, 3) = 0.0f;
  z.at<float>(0, 4) = -1.0f;
  DepthFrame f;
  set_inverse_depth_from_truth(z, 0.05, f);
  ASSERT_EQ(f.inv_depth_per_m.size(), z.size());
  EXPECT_FLOAT_EQ(f.inv_depth_per_m.at<float>(0, 0), 0.25f);
  EXPECT_FLOAT_EQ(f.inv_depth_var.at<float>(0, 0), static_cast<float>(0.0125 * 0.0125));  // sigma = 0.05 * mu
  EXPECT_FLOAT_EQ(f.inv_depth_per_m.at<float>(0, 1), 0.5f);
  EXPECT_FLOAT_EQ(f.inv_depth_var.at<float>(0, 1), static_cast<float>(0.025 * 0.025));
  for (int u = 2; u < 5; ++u) {  // no depth: no estimate
    EXPECT_EQ(f.inv_depth_per_m.at<float>(0, u), 0.0f) << u;
    EXPECT_EQ(f.inv_depth_var.at<float>(0, u), 0.0f) << u;
  }
}

TEST(TrueDepth, ZeroSigmaIsANegligibleButValidVariance) {
  cv::Mat z(2, 2, CV_32FC1, cv::Scalar(3.0f));
  DepthFrame f;
  set_inverse_depth_from_truth(z, 0.0, f);
  EXPECT_FLOAT_EQ(f.inv_depth_per_m.at<float>(1, 1), 1.0f / 3.0f);
  EXPECT_GT(f.inv_depth_var.at<float>(1, 1), 0.0f);
  EXPECT_LT(f.inv_depth_var.at<float>(1, 1), 1e-9f);
}

TEST(TrueDepth, RefusesAnotherTypeAndAnOutOfRangeSigma) {
  DepthFrame f;
  EXPECT_THROW(set_inverse_depth_from_truth(cv::Mat(2, 2, CV_16UC1, cv::Scalar(1000)), 0.05, f), std::invalid_argument);
  const cv::Mat z(2, 2, CV_32FC1, cv::Scalar(3.0f));
  EXPECT_THROW(set_inverse_depth_from_truth(z, -0.01, f), std::invalid_argument);
  EXPECT_THROW(set_inverse_depth_from_truth(z, 0.6, f), std::invalid_argument);
  EXPECT_THROW(set_inverse_depth_from_truth(z, std::numeric_limits<double>::quiet_NaN(), f), std::invalid_argument);
}

double median_occupied_x(const octomap::OcTree& t) {
  std::vector<double> xs;
  for (auto it = t.begin_leafs(); it != t.end_leafs(); ++it) {
    if (t.isNodeOccupied(*it)) xs.push_back(it.getX());
  }
  if (xs.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::nth_element(xs.begin(), xs.begin() + static_cast<std::ptrdiff_t>(xs.size() / 2), xs.end());
  return xs[xs.size() / 2];
}

TEST(TrueDepth, AWallAt4mLandsAtZOverOnePlusMinusSigmaInTheNearAndFarMaps) {
  DepthFrame f = test::empty_frame(64, 48, 40.0, test::looking_along_x(kCam));
  // A wall 4 m along the optical axis: depth (camera z) 4 m at every pixel.
  set_inverse_depth_from_truth(cv::Mat(48, 64, CV_32FC1, cv::Scalar(4.0f)), 0.1, f);
  MultiHypothesisMap map(MapperOptions{});
  map.insert(f);
  EXPECT_NEAR(median_occupied_x(map.tree(Hypothesis::kMean)), kCam.x() + 4.0, 0.2);
  EXPECT_NEAR(median_occupied_x(map.tree(Hypothesis::kNear)), kCam.x() + 4.0 / 1.1, 0.2);  // 3.64 m
  EXPECT_NEAR(median_occupied_x(map.tree(Hypothesis::kFar)), kCam.x() + 4.0 / 0.9, 0.2);   // 4.44 m
}

}  // namespace
}  // namespace mav::mapper
