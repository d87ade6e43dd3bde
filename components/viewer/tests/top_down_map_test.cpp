// The page's top-down map with known pixels: world (x, y) lands at u = size/2 + (x - cx) s,
// v = size/2 - (y - cy) s; the chosen trajectory, the obstacles and the vehicle have their colours.
#include <gtest/gtest.h>

#include <cmath>

#include "mav_viewer/top_down_map.hpp"

using namespace mav::viewer;

namespace {
cv::Vec3b bgr(const std::array<unsigned char, 3>& c) { return {c[0], c[1], c[2]}; }

MapViewOptions small_view() {  // 200 px over 20 m: 10 px/m, centre pixel (100, 100)
  MapViewOptions o;
  o.size_px = 200;
  o.span_m = 20.0;
  o.grid_m = 5.0;
  return o;
}
}  // namespace

TEST(TopDownMap, DrawsTheSceneWhereTheProjectionSays) {
  MapScene s;
  s.vehicle = MapVehicle{0.0, 0.0, 0.0};
  s.chosen = {{0.0, 0.0}, {2.5, 0.0}, {5.0, 0.0}};
  s.occupied_mean = {{-5.0, 5.0}};
  s.occupied_near = {{-3.0, -7.0}};
  s.path_estimated = {{-8.0, -2.0}, {-6.0, -2.0}};
  s.path_truth = {{-8.0, 2.0}, {-6.0, 2.0}};
  s.library = {{{0.0, 0.0}, {3.0, 3.0}}};
  const cv::Mat img = render_top_down_map(s, small_view());
  ASSERT_EQ(img.rows, 200);
  ASSERT_EQ(img.cols, 200);
  EXPECT_EQ(img.at<cv::Vec3b>(100, 130), bgr(MapColours::kChosen));       // (3, 0)
  EXPECT_EQ(img.at<cv::Vec3b>(100, 145), bgr(MapColours::kChosen));       // (4.5, 0)
  EXPECT_EQ(img.at<cv::Vec3b>(50, 50), bgr(MapColours::kOccupiedMean));   // (-5, 5)
  EXPECT_EQ(img.at<cv::Vec3b>(170, 70), bgr(MapColours::kOccupiedNear));  // (-3, -7)
  EXPECT_EQ(img.at<cv::Vec3b>(120, 30), bgr(MapColours::kPathEstimated)); // (-7, -2)
  EXPECT_EQ(img.at<cv::Vec3b>(80, 30), bgr(MapColours::kPathTruth));      // (-7, 2)
  EXPECT_EQ(img.at<cv::Vec3b>(80, 120), bgr(MapColours::kLibrary));       // (2, 2)
  EXPECT_EQ(img.at<cv::Vec3b>(100, 100), bgr(MapColours::kVehicle));
  EXPECT_EQ(img.at<cv::Vec3b>(20, 180), bgr(MapColours::kBackground));    // (8, 8): nothing there
  EXPECT_EQ(img.at<cv::Vec3b>(20, 150), bgr(MapColours::kGrid));          // x = 5 m grid line
}

TEST(TopDownMap, FollowsTheVehicle) {
  MapScene s;
  s.vehicle = MapVehicle{100.0, -40.0, M_PI / 2.0};
  s.occupied_mean = {{102.0, -40.0}};
  const cv::Mat img = render_top_down_map(s, small_view());
  EXPECT_EQ(img.at<cv::Vec3b>(100, 120), bgr(MapColours::kOccupiedMean));
  EXPECT_EQ(img.at<cv::Vec3b>(92, 100), bgr(MapColours::kVehicle));  // heading +y: the tick points up
  EXPECT_EQ(img.at<cv::Vec3b>(105, 112), bgr(MapColours::kBackground));
}

TEST(TopDownMap, BeforeAnyPoseTheWorldOriginIsInTheMiddle) {
  MapScene s;
  s.chosen = {{0.0, 0.0}, {0.0, 5.0}};
  const cv::Mat img = render_top_down_map(s, small_view());
  EXPECT_EQ(img.at<cv::Vec3b>(70, 100), bgr(MapColours::kChosen));  // (0, 3)
}

TEST(TopDownMap, BadViewOptionsAreRefusedByName) {
  MapViewOptions o = small_view();
  o.span_m = 0.5;
  try {
    render_top_down_map({}, o);
    FAIL() << "accepted";
  } catch (const mav::config::ConfigError& e) {
    EXPECT_EQ(e.key(), "span_m");
  }
  const auto node = mav::config::Node::from_string("size_px: 100000\n", "viewer.yaml");
  EXPECT_THROW(MapViewOptions::from_config(node), mav::config::ConfigError);
  EXPECT_THROW(MapViewOptions::from_config(mav::config::Node::from_string("spam_m: 3\n", "viewer.yaml")),
               mav::config::ConfigError);
}

TEST(FlightPath, ThinsByDistanceAndKeepsTheNewestWithinItsBound) {
  FlightPath p(3, 0.5);
  EXPECT_TRUE(p.add(0.0, 0.0));
  EXPECT_FALSE(p.add(0.1, 0.0));  // closer than 0.5 m
  EXPECT_TRUE(p.add(1.0, 0.0));
  EXPECT_TRUE(p.add(2.0, 0.0));
  EXPECT_TRUE(p.add(3.0, 0.0));
  EXPECT_FALSE(p.add(NAN, 0.0));
  ASSERT_EQ(p.points().size(), 3u);
  EXPECT_EQ(p.points().front()[0], 1.0);
  EXPECT_EQ(p.points().back()[0], 3.0);
}

TEST(PlaceLibrary, RotatesTheHeadingFrameAndMovesItToTheStart) {
  mav::planner::TrajectoryLibrary lib;
  mav::planner::LibraryTrajectory t;
  t.samples = {{0.0, 0.0, 0.0, 0.0}, {5.0, 5.0, 0.0, 0.0}, {6.0, 5.0, 1.0, 0.0}};
  lib.trajectories.push_back(t);
  const auto placed = place_library(lib, {1.0, 2.0, 1.5}, M_PI / 2.0);
  ASSERT_EQ(placed.size(), 1u);
  ASSERT_EQ(placed[0].size(), 3u);
  EXPECT_NEAR(placed[0][0][0], 1.0, 1e-12);
  EXPECT_NEAR(placed[0][0][1], 2.0, 1e-12);
  EXPECT_NEAR(placed[0][1][0], 1.0, 1e-12);  // 5 m forward = +y when heading is +90 deg
  EXPECT_NEAR(placed[0][1][1], 7.0, 1e-12);
  EXPECT_NEAR(placed[0][2][0], 0.0, 1e-12);  // 1 m left of forward = -x
  EXPECT_NEAR(placed[0][2][1], 7.0, 1e-12);
  EXPECT_EQ(placed[0][2][2], 1.5);
}
