#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "mav_evaluation/charts.hpp"
#include "mav_evaluation/ply_writer.hpp"

using namespace mav::evaluation;

namespace {

/// Pixels of exactly `color` in `image`.
int count_color(const cv::Mat& image, const cv::Scalar& color) {
  cv::Mat mask;
  cv::inRange(image, color, color, mask);
  return cv::countNonZero(mask);
}

}  // namespace

TEST(Charts, BarHeightsAreProportionalToTheValues) {
  BarChart chart;
  chart.title = "depth RMSE";
  chart.categories = {"a", "b"};
  chart.series = {{"one", {1.0, 2.0}, cv::Scalar(0, 0, 255)}};
  chart.y_max = 4.0;
  const cv::Mat image = draw_bar_chart(chart, cv::Size(400, 300));
  ASSERT_EQ(image.type(), CV_8UC3);
  // Column through the middle of each bar: count the red pixels.
  const int area_w = 400 - 100;
  auto red_in_column = [&](int x) {
    int n = 0;
    for (int y = 0; y < image.rows; ++y) n += image.at<cv::Vec3b>(y, x) == cv::Vec3b(0, 0, 255) ? 1 : 0;
    return n;
  };
  const int h1 = red_in_column(80 + area_w / 4), h2 = red_in_column(80 + 3 * area_w / 4);
  EXPECT_NEAR(static_cast<double>(h2) / h1, 2.0, 0.05);
  EXPECT_GT(count_color(image, cv::Scalar(0, 0, 255)), 1000);
}

TEST(Charts, MismatchedSeriesAreRefused) {
  BarChart chart;
  chart.categories = {"a", "b"};
  chart.series = {{"one", {1.0}}};
  EXPECT_THROW(draw_bar_chart(chart), std::invalid_argument);
  LinePlot plot;
  plot.series = {{"s", {1, 2}, {1}}};
  EXPECT_THROW(draw_line_plot(plot), std::invalid_argument);
}

TEST(Charts, LinePlotDrawsEverySeriesAndSurvivesNan) {
  LinePlot plot;
  plot.series = {{"up", {0, 1, 2}, {0, 1, 2}, cv::Scalar(255, 0, 0)},
                 {"gap", {0, 1, 2}, {2, std::nan(""), 0}, cv::Scalar(0, 200, 0)}};
  plot.equal_aspect = true;
  const cv::Mat image = draw_line_plot(plot, cv::Size(400, 300));
  EXPECT_GT(count_color(image, cv::Scalar(255, 0, 0)), 50);
  EXPECT_GT(count_color(image, cv::Scalar(0, 200, 0)), 0);
}

TEST(Ply, WritesAHeaderAndOneLinePerFinitePoint) {
  const std::string path = ::testing::TempDir() + "/eval_test.ply";
  const std::size_t n = write_ply(path, {{Eigen::Vector3f(1, 2, 3), 10}, {Eigen::Vector3f::Constant(NAN), 0}});
  EXPECT_EQ(n, 1u);
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("element vertex 1\n"), std::string::npos);
  EXPECT_NE(text.find("1 2 3 10 10 10\n"), std::string::npos);
  EXPECT_THROW(write_ply("/nonexistent/dir/x.ply", {}), std::runtime_error);
}

TEST(Charts, ErrorBarsSpanValuePlusMinusError) {
  BarChart chart;
  chart.categories = {"a"};
  chart.series = {{"one", {2.0}, cv::Scalar(0, 0, 255), {1.0}}};
  chart.y_max = 4.0;
  const cv::Mat image = draw_bar_chart(chart, cv::Size(400, 300));
  // The bar's centre column (the blackest inside the plot): black from value + error (3) down
  // into the bar to value - error (1), 2 units of 4 over the plot's height (+ the frame's edges).
  const int area_h = 300 - 100;
  int black = 0;
  for (int x = 100; x < 370; ++x) {  // inside the frame's edges at 80 and 380
    int n = 0;
    for (int y = 0; y < image.rows; ++y) n += image.at<cv::Vec3b>(y, x) == cv::Vec3b(0, 0, 0) ? 1 : 0;
    black = std::max(black, n);
  }
  EXPECT_NEAR(black, area_h / 2, 6);
  chart.series[0].errors = {1.0, 2.0};
  EXPECT_THROW(draw_bar_chart(chart), std::invalid_argument);
}

TEST(Charts, ALowerBoundBarGetsAnArrowUpAboveIt) {
  BarChart chart;
  chart.categories = {"a", "b"};
  chart.series = {{"one", {2.0, 2.0}, cv::Scalar(0, 0, 255), {}, {false, true}}};
  chart.y_max = 4.0;
  const cv::Mat image = draw_bar_chart(chart, cv::Size(400, 300));
  // Above each bar's centre, between the bar's top and the label: black only over the bound.
  const int area_w = 400 - 100, bar_top = 40 + (300 - 100) / 2;
  auto black_above = [&](int x) {
    int n = 0;
    for (int y = bar_top - 20; y < bar_top - 4; ++y) {
      for (int dx = -2; dx <= 2; ++dx) n += image.at<cv::Vec3b>(y, x + dx) == cv::Vec3b(0, 0, 0) ? 1 : 0;
    }
    return n;
  };
  EXPECT_EQ(black_above(80 + area_w / 4), 0);
  EXPECT_GE(black_above(80 + 3 * area_w / 4), 10);
  chart.series[0].lower_bounds = {true};
  EXPECT_THROW(draw_bar_chart(chart), std::invalid_argument);
}
