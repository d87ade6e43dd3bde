// The depth image: inverse depth -> the paper's inverted jet (near red, far blue, no estimate
// black) through components/sensors' colour map, and the PNG it travels as.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "mav_viewer/depth_view.hpp"

using mav::viewer::inverse_depth_to_jet;

namespace {
cv::Vec3b jet_of_index(int index) {  // OpenCV's own jet: what the inverted map must match
  cv::Mat i(1, 1, CV_8UC1, cv::Scalar(index)), c;
  cv::applyColorMap(i, c, cv::COLORMAP_JET);
  return c.at<cv::Vec3b>(0, 0);
}
}  // namespace

TEST(DepthView, KnownDepthsGetTheInvertedJetColours) {
  // near_m 0.5 -> index 255 (red end), far_m 20 -> index 0 (blue end), 4 m -> 255 - 3.5 * 255 / 19.5 = 209.2.
  const std::vector<float> inv = {2.0f, 0.05f, 0.25f, 0.0f, NAN, -1.0f, 10.0f, 0.01f};
  const cv::Mat c = inverse_depth_to_jet(inv, 4, 2);
  ASSERT_EQ(c.type(), CV_8UC3);
  ASSERT_EQ(c.rows, 2);
  ASSERT_EQ(c.cols, 4);
  EXPECT_EQ(c.at<cv::Vec3b>(0, 0), jet_of_index(255));
  EXPECT_EQ(c.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 128));  // BGR: dark red
  EXPECT_EQ(c.at<cv::Vec3b>(0, 1), jet_of_index(0));
  EXPECT_EQ(c.at<cv::Vec3b>(0, 1), cv::Vec3b(128, 0, 0));  // BGR: dark blue
  EXPECT_EQ(c.at<cv::Vec3b>(0, 2), jet_of_index(209));
  EXPECT_EQ(c.at<cv::Vec3b>(0, 3), cv::Vec3b(0, 0, 0));   // no estimate
  EXPECT_EQ(c.at<cv::Vec3b>(1, 0), cv::Vec3b(0, 0, 0));   // NaN
  EXPECT_EQ(c.at<cv::Vec3b>(1, 1), cv::Vec3b(0, 0, 0));   // negative
  EXPECT_EQ(c.at<cv::Vec3b>(1, 2), jet_of_index(255));    // 0.1 m: nearer than near_m clamps to red
  EXPECT_EQ(c.at<cv::Vec3b>(1, 3), jet_of_index(0));      // 100 m: beyond far_m clamps to blue
}

TEST(DepthView, RangeComesFromTheOptions) {
  mav::sensors::DepthColormapOptions o;
  o.near_m = 1.0;
  o.far_m = 5.0;  // 2 m -> 255 - 1 * 255 / 4 = 191.25
  const std::vector<float> inv = {1.0f, 0.2f, 0.5f};
  const cv::Mat c = inverse_depth_to_jet(inv, 3, 1, o);
  EXPECT_EQ(c.at<cv::Vec3b>(0, 0), jet_of_index(255));
  EXPECT_EQ(c.at<cv::Vec3b>(0, 1), jet_of_index(0));
  EXPECT_EQ(c.at<cv::Vec3b>(0, 2), jet_of_index(191));
}

TEST(DepthView, RefusesAMapOfTheWrongSize) {
  const std::vector<float> inv(5, 1.0f);
  try {
    inverse_depth_to_jet(inv, 2, 2);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("5 values is not 2 x 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(inverse_depth_to_jet({}, 0, 0), std::invalid_argument);
}

TEST(DepthView, PngAndJpegDecodeBack) {
  cv::Mat img(8, 8, CV_8UC3, cv::Scalar(10, 20, 30));
  img.at<cv::Vec3b>(3, 4) = cv::Vec3b(255, 0, 255);
  const auto png = mav::viewer::encode_png(img);
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png[1], 'P');
  const cv::Mat back = cv::imdecode(png, cv::IMREAD_COLOR);
  EXPECT_EQ(cv::norm(back, img, cv::NORM_INF), 0.0);
  const auto jpg = mav::viewer::encode_jpeg(img, 90);
  ASSERT_GT(jpg.size(), 2u);
  EXPECT_EQ(jpg[0], 0xff);
  EXPECT_EQ(jpg[1], 0xd8);
}
