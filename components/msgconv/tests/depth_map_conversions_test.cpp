#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mav_msgconv/depth_map_conversions.hpp"
#include "mav_msgconv/sensor_conversions.hpp"

using namespace mav::msgconv;

namespace {

/// A 4x3 pair with estimates at (u, v) = (1, 0), (3, 1), (0, 2) and invalid values elsewhere.
void example_pair(cv::Mat& inv, cv::Mat& var) {
  inv = cv::Mat(3, 4, CV_32FC1, cv::Scalar(0.0f));
  var = cv::Mat(3, 4, CV_32FC1, cv::Scalar(0.0f));
  inv.at<float>(0, 1) = 0.5f;
  var.at<float>(0, 1) = 1e-3f;
  inv.at<float>(1, 3) = 0.25f;
  var.at<float>(1, 3) = 2e-3f;
  inv.at<float>(2, 0) = 2.0f;
  var.at<float>(2, 0) = 3e-3f;
  inv.at<float>(1, 1) = std::numeric_limits<float>::quiet_NaN();  // not an estimate
  var.at<float>(1, 1) = 1e-3f;
  inv.at<float>(2, 2) = 1.0f;  // no variance: not an estimate
  inv.at<float>(0, 0) = -1.0f;
  var.at<float>(0, 0) = 1e-3f;
}

}  // namespace

TEST(DepthMapConversions, OnlyThePixelsWithAnEstimateTravelAndComeBackInPlace) {
  cv::Mat inv, var;
  example_pair(inv, var);
  mav::msg::DepthMap m;
  set_depth_pixels(m, inv, var);
  EXPECT_EQ(m.width(), 4u);
  EXPECT_EQ(m.height(), 3u);
  EXPECT_EQ(m.pixel_index(), (std::vector<std::uint32_t>{1, 7, 8}));  // v * 4 + u
  EXPECT_EQ(m.inv_depth_per_m(), (std::vector<float>{0.5f, 0.25f, 2.0f}));
  EXPECT_EQ(m.inv_depth_var(), (std::vector<float>{1e-3f, 2e-3f, 3e-3f}));
  EXPECT_FALSE(check_depth_pixels(m));

  const DenseDepth d = to_dense_depth(m);
  ASSERT_EQ(d.inv_depth_per_m.size(), cv::Size(4, 3));
  EXPECT_EQ(d.inv_depth_per_m.at<float>(0, 1), 0.5f);
  EXPECT_EQ(d.inv_depth_var.at<float>(1, 3), 2e-3f);
  EXPECT_EQ(d.inv_depth_per_m.at<float>(2, 0), 2.0f);
  EXPECT_EQ(cv::countNonZero(d.inv_depth_per_m), 3);  // the invalid pixels are 0, as "no estimate"
  EXPECT_EQ(cv::countNonZero(d.inv_depth_var), 3);

  // Setting again replaces, never appends.
  set_depth_pixels(m, inv, var);
  EXPECT_EQ(m.pixel_index().size(), 3u);
}

TEST(DepthMapConversions, MalformedPixelPartsAreRefusedWithAReason) {
  cv::Mat inv, var;
  example_pair(inv, var);
  mav::msg::DepthMap good;
  set_depth_pixels(good, inv, var);
  const auto refused = [&](auto change, const std::string& expected) {
    mav::msg::DepthMap m = good;
    change(m);
    const auto why = check_depth_pixels(m);
    ASSERT_TRUE(why) << expected;
    EXPECT_NE(why->find(expected), std::string::npos) << *why;
  };
  refused([](mav::msg::DepthMap& m) { m.width(0); }, "size 0x3");
  refused([](mav::msg::DepthMap& m) { m.height(9000); }, "allowed 1..8192");
  refused([](mav::msg::DepthMap& m) { m.inv_depth_var().pop_back(); }, "expected one each");
  refused([](mav::msg::DepthMap& m) { m.pixel_index()[2] = 12; }, "outside the 12-pixel image");
  refused([](mav::msg::DepthMap& m) { m.pixel_index()[1] = 1; }, "not strictly increasing at entry 1");
  refused([](mav::msg::DepthMap& m) { m.inv_depth_per_m()[0] = std::numeric_limits<float>::infinity(); },
          "estimate 0 not finite");
  refused([](mav::msg::DepthMap& m) { m.inv_depth_var()[2] = 0.0f; }, "estimate 2 not finite and positive");
  refused(
      [](mav::msg::DepthMap& m) {
        m.width(1);
        m.height(2);
      },
      "1x2 carries 3 estimates");
  EXPECT_THROW(set_depth_pixels(good, inv, cv::Mat(2, 2, CV_32FC1)), std::invalid_argument);
}

TEST(DepthMapConversions, A16UC1MillimetreDepthBecomesMetresWithNaNWhereNone) {
  sensor_msgs::msg::Image m;
  m.encoding("16UC1");
  m.width(3);
  m.height(1);
  m.step(6);
  const std::uint16_t mm[3] = {1500, 0, 65535};
  m.data(std::vector<std::uint8_t>(reinterpret_cast<const std::uint8_t*>(mm),
                                   reinterpret_cast<const std::uint8_t*>(mm) + sizeof(mm)));
  const ImageResult r = to_gray_or_float(m);
  ASSERT_TRUE(r.ok()) << r.error;
  ASSERT_EQ(r.image.type(), CV_32FC1);
  EXPECT_FLOAT_EQ(r.image.at<float>(0, 0), 1.5f);
  EXPECT_TRUE(std::isnan(r.image.at<float>(0, 1)));
  EXPECT_FLOAT_EQ(r.image.at<float>(0, 2), 65.535f);
  m.data().pop_back();
  EXPECT_FALSE(to_gray_or_float(m).ok());
}
