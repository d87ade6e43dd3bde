// mav_viewer end to end on this test's DDS domain: a seeded scene (camera JPEG, depth map, VO
// pose, state, ground truth, chosen trajectory, obstacle maps, wind) is published while
//  - the official Foxglove client (@foxglove/ws-protocol from the npm registry, run with the
//    machine's Node.js) connects, subscribes to every advertised channel and decodes the frames:
//    the channels, their schemas and the decoded content (image sizes, pose values, point counts)
//    are what was published;
//  - headless Chromium (Debian's chromium) opens the live page: the screenshot shows the camera,
//    the depth in inverted jet and the map with the chosen trajectory drawn, and the page's frame
//    counter advances between two loads.
// The servers bind to 127.0.0.1 on ports the kernel picks (--ws-port 0 --http-port 0), read back
// from the viewer's log.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <regex>
#include <thread>

#include "dds_test_domain.hpp"
#include "mav_msgconv/depth_map_conversions.hpp"
#include "mav_controlPubSubTypes.h"
#include "mav_mappingPubSubTypes.h"
#include "mav_perceptionPubSubTypes.h"
#include "mav_planningPubSubTypes.h"
#include "mav_runtime/pubsub.hpp"
#include "mav_runtime/topics.hpp"
#include "mav_simPubSubTypes.h"
#include "mav_statePubSubTypes.h"
#include "process.hpp"
#include "sensor_msgsPubSubTypes.h"

namespace {

namespace fs = std::filesystem;
using mav::runtime::Stream;
using mav::test::ChildProcess;
using nlohmann::json;

std::string source_dir() {
  const char* d = std::getenv("MAV_SOURCE_DIR");
  return d ? d : ".";
}

bool have_program(const std::string& name) {
  return mav::test::run_command("command -v " + name).exit_code == 0;
}

template <class PubSubT>
mav::runtime::Publisher<PubSubT> publisher(mav::runtime::Participant& p, Stream s) {
  return mav::runtime::make_publisher<PubSubT>(p, mav::runtime::topic_name("mav1", s),
                                               std::string(mav::runtime::stream_info(s).qos_profile));
}

// The scene, in numbers the assertions below name.
constexpr int kCameraW = 64, kCameraH = 48;  // solid orange camera frame
constexpr int kDepthW = 32, kDepthH = 24;    // left half 0.5 m (jet red), right half no estimate
const cv::Vec3b kOrangeBgr(0, 128, 255);
constexpr double kStateX = 4.0, kStateY = 5.0, kHeightZ = 1.5;
constexpr int kTrajectoryPoints = 21;        // straight 5 m along +x, library trajectory 0

/// Publishes every stream the viewer reads, 20 rounds a second, from a thread of its own.
class Scene {
 public:
  explicit Scene(mav::runtime::Participant& p)
      : camera_(publisher<sensor_msgs::msg::CompressedImagePubSubType>(p, Stream::kFrontCompressed)),
        depth_(publisher<mav::msg::DepthMapPubSubType>(p, Stream::kDepthMap)),
        vo_(publisher<mav::msg::VoPosePubSubType>(p, Stream::kVoPose)),
        state_(publisher<mav::msg::VehicleStatePubSubType>(p, Stream::kState)),
        truth_(publisher<mav::msg::GroundTruthPubSubType>(p, Stream::kGroundTruth)),
        trajectory_(publisher<mav::msg::TrajectoryPubSubType>(p, Stream::kTrajectory)),
        obstacles_(publisher<mav::msg::ObstacleMapPubSubType>(p, Stream::kObstacleMap)),
        wind_(publisher<mav::msg::WindEstimatePubSubType>(p, Stream::kWindEstimate)) {
    cv::Mat img(kCameraH, kCameraW, CV_8UC3, cv::Scalar(kOrangeBgr[0], kOrangeBgr[1], kOrangeBgr[2]));
    cv::imencode(".jpg", img, jpeg_, {cv::IMWRITE_JPEG_QUALITY, 95});
  }
  ~Scene() { stop(); }

  bool all_matched() const {
    return camera_.matched_subscribers() > 0 && depth_.matched_subscribers() > 0 && vo_.matched_subscribers() > 0 &&
           state_.matched_subscribers() > 0 && truth_.matched_subscribers() > 0 &&
           trajectory_.matched_subscribers() > 0 && obstacles_.matched_subscribers() > 0 &&
           wind_.matched_subscribers() > 0;
  }

  void start() {
    thread_ = std::thread([this] {
      for (std::uint32_t k = 0; !stop_; ++k) {
        publish(k);
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
    });
  }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }

 private:
  void publish(std::uint32_t k) {
    const std::int64_t t_ns = 1'000'000'000 + static_cast<std::int64_t>(k) * 50'000'000;
    sensor_msgs::msg::CompressedImage c;
    c.header().stamp().sec(static_cast<std::int32_t>(t_ns / 1'000'000'000));
    c.header().stamp().nanosec(static_cast<std::uint32_t>(t_ns % 1'000'000'000));
    c.header().frame_id("cam_front");
    c.format("jpeg");
    c.data(jpeg_);
    camera_.publish(c);

    mav::msg::DepthMap d;
    d.vehicle_id("mav1");
    d.header().t_ns(t_ns);
    d.header().seq(k);
    d.header().frame_id("cam_front");
    d.width(kDepthW);
    d.height(kDepthH);
    cv::Mat inv(kDepthH, kDepthW, CV_32FC1, cv::Scalar(0.0f));
    inv(cv::Rect(0, 0, kDepthW / 2, kDepthH)).setTo(2.0f);  // 0.5 m: near, red
    mav::msgconv::set_depth_pixels(d, inv, cv::Mat(kDepthH, kDepthW, CV_32FC1, cv::Scalar(0.01f)));
    depth_.publish(d);

    mav::msg::VoPose v;
    v.vehicle_id("mav1");
    v.header().t_ns(t_ns);
    v.header().frame_id("world");
    v.pos_w_m({1.0, 2.0, 3.0});
    v.quat_w_c({0.0, 0.0, 0.0, 1.0});
    v.status(mav::msg::TRACKING_GOOD);
    vo_.publish(v);

    mav::msg::VehicleState s;
    s.vehicle_id("mav1");
    s.header().t_ns(t_ns);
    s.header().frame_id("world");
    s.pos_w_m({kStateX, kStateY, kHeightZ});
    s.quat_w_b({0.0, 0.0, 0.0, 1.0});
    s.valid(true);
    state_.publish(s);

    mav::msg::GroundTruth g;
    g.vehicle_id("mav1");
    g.header().t_ns(t_ns);
    g.pos_w_m({kStateX, kStateY, kHeightZ});
    g.quat_w_b({0.0, 0.0, 0.0, 1.0});
    truth_.publish(g);

    mav::msg::Trajectory t;
    t.vehicle_id("mav1");
    t.header().t_ns(t_ns);
    t.header().frame_id("world");
    t.start_t_ns(t_ns);
    t.library_index(0);
    for (int i = 0; i < kTrajectoryPoints; ++i) {
      mav::msg::TrajectoryPoint p;
      p.t_from_start_s(i * 0.25 / 1.5);
      p.pos_w_m({kStateX + 0.25 * i, kStateY, kHeightZ});
      p.vel_w_mps({1.5, 0.0, 0.0});
      p.yaw_rad(0.0);
      t.points().push_back(p);
    }
    trajectory_.publish(t);

    mav::msg::ObstacleMap o;
    o.vehicle_id("mav1");
    o.header().t_ns(t_ns);
    o.header().frame_id("world");
    o.resolution_m(0.2);
    o.counts({2, 1, 1});
    o.occupied_w_m({6.0f, 5.0f, 1.5f, 7.0f, 5.5f, 1.5f, 6.5f, 4.0f, 1.5f, 8.0f, 6.0f, 1.5f});
    obstacles_.publish(o);

    mav::msg::WindEstimate w;
    w.vehicle_id("mav1");
    w.header().t_ns(t_ns);
    w.bias({0.1, 0.2, 0.3, 0.4, 0.0});
    w.window_size(50);
    w.applied(true);
    wind_.publish(w);
  }

  std::vector<std::uint8_t> jpeg_;
  mav::runtime::Publisher<sensor_msgs::msg::CompressedImagePubSubType> camera_;
  mav::runtime::Publisher<mav::msg::DepthMapPubSubType> depth_;
  mav::runtime::Publisher<mav::msg::VoPosePubSubType> vo_;
  mav::runtime::Publisher<mav::msg::VehicleStatePubSubType> state_;
  mav::runtime::Publisher<mav::msg::GroundTruthPubSubType> truth_;
  mav::runtime::Publisher<mav::msg::TrajectoryPubSubType> trajectory_;
  mav::runtime::Publisher<mav::msg::ObstacleMapPubSubType> obstacles_;
  mav::runtime::Publisher<mav::msg::WindEstimatePubSubType> wind_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

/// mav_viewer on this test's domain; the ports it bound, from its log.
class Viewer {
 public:
  explicit Viewer(const std::string& args)
      : log_(fs::temp_directory_path() / ("mav_viewer_test_" + std::to_string(::getpid()) + ".log")),
        process_(mav::test::bin_dir() + "/mav_viewer --domain " + std::to_string(mav::test::test_domain_id()) +
                     " --bind-address 127.0.0.1 " + args,
                 log_.string()) {}
  ~Viewer() { fs::remove(log_); }

  /// The URL the log announces after `prefix` ("ws://" or "http://"), "" if none within 20 s.
  std::string url(const std::string& scheme) {
    const std::regex re(scheme + R"(://127\.0\.0\.1:(\d+))");
    std::string found;
    mav::test::wait_until(
        [&] {
          std::smatch m;
          const std::string text = log();
          if (std::regex_search(text, m, re)) found = m.str(0);
          return !found.empty();
        },
        std::chrono::seconds(20));
    return found;
  }
  std::string log() const { return mav::test::slurp(log_.string()); }
  int stop() { return process_.stop(); }

 private:
  fs::path log_;
  ChildProcess process_;
};

const json* channel(const json& summary, const std::string& topic) {
  for (const auto& c : summary["channels"]) {
    if (c["topic"] == topic) return &c;
  }
  return nullptr;
}

TEST(Viewer, FoxgloveClientSubscribesToEveryChannelAndDecodesWhatWasPublished) {
  if (!have_program("node")) GTEST_SKIP() << "Node.js is not installed (deploy/setup.sh installs it)";
  const std::string client = source_dir() + "/tests/interop/foxglove/client.mjs";
  ASSERT_TRUE(fs::exists(source_dir() + "/tests/interop/foxglove/node_modules"))
      << "run tests/interop/foxglove/install.sh (deploy/setup.sh does)";

  mav::test::TestParticipant node("viewer_test_scene");
  Scene scene(node.participant());
  Viewer viewer("--ws-port 0 --http-port -1");
  const std::string url = viewer.url("ws");
  ASSERT_FALSE(url.empty()) << viewer.log();
  ASSERT_TRUE(mav::test::wait_until([&] { return scene.all_matched(); }, std::chrono::seconds(20))) << viewer.log();
  scene.start();

  const std::vector<std::string> topics = {
      "/mav1/camera/front/image_raw/compressed", "/mav1/vo/depth/inverted_jet", "/mav1/vo/pose",
      "/mav1/state/pose", "/mav1/sim/ground_truth/pose", "/mav1/plan/trajectory", "/mav1/plan/library",
      "/mav1/map/obstacles/mean", "/mav1/map/obstacles/near", "/mav1/map/obstacles/far", "/mav1/control/wind",
      "/mav1/viewer/rates"};
  std::string expect;
  for (const auto& t : topics) expect += (expect.empty() ? "" : ",") + t;
  const auto r = mav::test::run_command("node " + client + " " + url + " --seconds 30 --min 2 --expect " + expect);
  scene.stop();
  ASSERT_EQ(r.exit_code, 0) << r.err << "\n" << r.out << "\n" << viewer.log();
  const json s = json::parse(r.out);
  EXPECT_EQ(viewer.stop(), 0) << viewer.log();

  EXPECT_EQ(s["server"]["subprotocol"], "foxglove.websocket.v1");
  EXPECT_NE(s["server"]["name"].get<std::string>().find("mav1"), std::string::npos);
  EXPECT_TRUE(s["statuses"].empty()) << s["statuses"].dump();
  EXPECT_EQ(s["channels"].size(), topics.size());
  for (const auto& c : s["channels"]) {
    EXPECT_EQ(c["encoding"], "json") << c["topic"];
    EXPECT_TRUE(c["schema_is_json"].get<bool>()) << c["topic"];
    EXPECT_EQ(c["decode_errors"], 0) << c["topic"] << " " << c.value("last_error", "");
    EXPECT_GE(c["count"].get<int>(), 2) << c["topic"];
  }

  const json* camera = channel(s, topics[0]);
  ASSERT_NE(camera, nullptr);
  EXPECT_EQ((*camera)["schemaName"], "foxglove.CompressedImage");
  EXPECT_EQ((*camera)["last"]["format"], "jpeg");
  EXPECT_EQ((*camera)["last"]["width"], kCameraW);
  EXPECT_EQ((*camera)["last"]["height"], kCameraH);
  EXPECT_EQ((*camera)["last"]["frame_id"], "cam_front");

  const json* depth = channel(s, topics[1]);
  ASSERT_NE(depth, nullptr);
  EXPECT_EQ((*depth)["last"]["format"], "png");
  EXPECT_EQ((*depth)["last"]["width"], kDepthW);
  EXPECT_EQ((*depth)["last"]["height"], kDepthH);

  const json* vo = channel(s, topics[2]);
  ASSERT_NE(vo, nullptr);
  EXPECT_EQ((*vo)["schemaName"], "foxglove.PoseInFrame");
  EXPECT_EQ((*vo)["last"]["position"], (json{{"x", 1.0}, {"y", 2.0}, {"z", 3.0}}));
  EXPECT_EQ((*vo)["last"]["orientation"]["w"], 1.0);
  const json* state = channel(s, topics[3]);
  ASSERT_NE(state, nullptr);
  EXPECT_EQ((*state)["last"]["position"], (json{{"x", kStateX}, {"y", kStateY}, {"z", kHeightZ}}));
  EXPECT_EQ((*state)["last"]["frame_id"], "world");
  const json* truth = channel(s, topics[4]);
  ASSERT_NE(truth, nullptr);
  EXPECT_EQ((*truth)["last"]["position"]["x"], kStateX);

  const json* traj = channel(s, topics[5]);
  ASSERT_NE(traj, nullptr);
  EXPECT_EQ((*traj)["schemaName"], "foxglove.PosesInFrame");
  EXPECT_EQ((*traj)["last"]["poses"], kTrajectoryPoints);
  EXPECT_EQ((*traj)["last"]["first"]["x"], kStateX);
  EXPECT_EQ((*traj)["last"]["last"]["x"], kStateX + 5.0);
  const json* library = channel(s, topics[6]);
  ASSERT_NE(library, nullptr);
  EXPECT_EQ((*library)["schemaName"], "foxglove.SceneUpdate");
  EXPECT_EQ((*library)["last"]["ids"], json::array({"trajectory_library"}));
  // The 78-trajectory library (config/planner/library.txt: 20 segments each, as a line list)
  // and the chosen trajectory as a strip through its 21 points.
  EXPECT_EQ((*library)["last"]["line_points"], json::array({json::array({78 * 20 * 2, kTrajectoryPoints})}));

  const json* mean = channel(s, topics[7]);
  ASSERT_NE(mean, nullptr);
  EXPECT_EQ((*mean)["schemaName"], "foxglove.PointCloud");
  EXPECT_EQ((*mean)["last"]["points"], 2);
  EXPECT_EQ((*mean)["last"]["first"], json::array({6.0, 5.0, 1.5}));
  EXPECT_EQ((*mean)["last"]["fields"], json::array({"x", "y", "z"}));
  EXPECT_EQ((*channel(s, topics[8]))["last"]["first"], json::array({6.5, 4.0, 1.5}));
  EXPECT_EQ((*channel(s, topics[9]))["last"]["first"], json::array({8.0, 6.0, 1.5}));

  const json* wind = channel(s, topics[10]);
  ASSERT_NE(wind, nullptr);
  EXPECT_EQ((*wind)["last"]["bias"][2], 0.3);
  EXPECT_TRUE((*wind)["last"]["applied"].get<bool>());

  const json* rates = channel(s, topics[11]);
  ASSERT_NE(rates, nullptr);
  bool camera_counted = false;
  for (const auto& st : (*rates)["last"]["stages"]) {
    camera_counted = camera_counted || (st["name"] == "camera" && st["count"].get<int>() > 0 &&
                                        st["topic"] == "/mav1/camera/front/image_raw/compressed");
  }
  EXPECT_TRUE(camera_counted) << (*rates)["last"].dump();
}

/// Pixels of `region` within `tolerance` (per channel) of `bgr`.
int count_near(const cv::Mat& img, const cv::Rect& region, const cv::Vec3b& bgr, int tolerance) {
  int n = 0;
  const cv::Mat roi = img(region);
  for (int r = 0; r < roi.rows; ++r) {
    for (int c = 0; c < roi.cols; ++c) {
      const cv::Vec3b p = roi.at<cv::Vec3b>(r, c);
      if (std::abs(p[0] - bgr[0]) <= tolerance && std::abs(p[1] - bgr[1]) <= tolerance &&
          std::abs(p[2] - bgr[2]) <= tolerance) {
        ++n;
      }
    }
  }
  return n;
}

std::string chromium_program() {
  for (const char* p : {"chromium", "chromium-browser", "chromium-headless-shell"}) {
    if (have_program(p)) return p;
  }
  return "";
}

/// Headless Chromium with a virtual-time budget now and then never exits, before or after its
/// work (seen in CI: the whole test ran into CTest's timeout; on an idle machine 2 of 3 runs in a
/// row once; known upstream for --virtual-time-budget and the new headless mode). Each run gets a
/// wall-clock limit; a run that had finished its work (the DOM dumped, the screenshot written)
/// counts, one that had not is tried again, up to five times. `hung` tells the caller that every
/// try ran past its limit (Chromium's trouble, not the page's).
mav::test::RunResult run_chromium(const std::string& command, const std::string& screenshot, bool& hung) {
  mav::test::RunResult r;
  hung = true;
  for (int attempt = 1; attempt <= 5; ++attempt) {
    if (!screenshot.empty()) fs::remove(screenshot);
    r = mav::test::run_command("timeout -k 5 30 " + command);
    const bool dom_done = r.out.find("</html>") != std::string::npos;
    const bool shot_done = screenshot.empty() || fs::exists(screenshot);
    if (r.exit_code == 0 || (dom_done && shot_done)) {
      r.exit_code = 0;
      hung = false;
      return r;
    }
    if (r.exit_code != 124 && r.exit_code != 137) hung = false;
    std::cerr << "chromium attempt " << attempt << " ended with status " << r.exit_code
              << (r.exit_code == 124 ? " (ran past 30 s)" : "") << "; trying again\n";
  }
  return r;
}

TEST(Viewer, LivePageInHeadlessChromiumShowsTheCameraDepthAndMapAndItsFrameCounterAdvances) {
  const std::string chromium = chromium_program();
  if (chromium.empty()) GTEST_SKIP() << "Chromium is not installed (deploy/setup.sh installs Debian's chromium)";
  // Against a sanitized viewer (3-5x slower) Chromium's virtual-time budget never ran out (3 of 3
  // runs past 45 s in the ASan build): the page is checked in the normal build only.
  if (std::getenv("MAV_SANITIZED")) GTEST_SKIP() << "sanitized build (" << std::getenv("MAV_SANITIZED") << ")";
  mav::test::TestParticipant node("viewer_test_scene");
  Scene scene(node.participant());
  Viewer viewer("--ws-port -1 --http-port 0");
  const std::string url = viewer.url("http");
  ASSERT_FALSE(url.empty()) << viewer.log();
  ASSERT_TRUE(mav::test::wait_until([&] { return scene.all_matched(); }, std::chrono::seconds(20))) << viewer.log();
  scene.start();

  const fs::path dir = fs::temp_directory_path() / ("mav_viewer_page_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  // Root has no sandbox here; virtual time lets the page's polling loop run ~3 s of its own
  // time (fetches are real: virtual time waits for them) before the picture is taken.
  const std::string browser = chromium + " --headless --no-sandbox --disable-gpu --hide-scrollbars --no-first-run" +
                              " --user-data-dir=" + (dir / "profile").string() +
                              " --window-size=1280,900 --virtual-time-budget=3000 ";
  const std::string shot = (dir / "page.png").string();
  // The page's frame counter as the DOM shows it after a load, and the stage table's presence.
  auto frame_of = [](const mav::test::RunResult& d) {
    std::smatch m;
    const std::regex re(R"re(id="frame">(\d+)<)re");
    EXPECT_TRUE(std::regex_search(d.out, m, re)) << d.out;
    EXPECT_NE(d.out.find("/mav1/camera/front/image_raw/compressed"), std::string::npos);  // the stage table
    return m.size() > 1 ? std::stoll(m[1].str()) : -1;
  };
  // First load: the screenshot and the DOM in one run (Chromium takes seconds to start here).
  bool hung = false;
  const auto r = run_chromium(browser + "--screenshot=" + shot + " --dump-dom " + url + "/", shot, hung);
  if (hung) GTEST_SKIP() << "headless Chromium ran past 30 s in each of 5 tries (its virtual-time hang): page not checked";
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const long long first = frame_of(r);
  const cv::Mat img = cv::imread(shot, cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty()) << r.err;
  ASSERT_EQ(img.cols, 1280);
  ASSERT_EQ(img.rows, 900);

  // Not blank.
  cv::Mat grey;
  cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  cv::Scalar mean, stddev;
  cv::meanStdDev(grey, mean, stddev);
  EXPECT_GT(stddev[0], 20.0);
  // The camera pane (640 x 480 at (0, 40)): the orange frame, scaled up.
  const cv::Rect camera(0, 40, 640, 480);
  EXPECT_GT(count_near(img, camera, kOrangeBgr, 40), camera.area() / 2);
  // The depth pane (at (640, 40)): the near half in jet red (BGR 0, 0, 128), the rest black.
  const cv::Rect depth(640, 40, 640, 480);
  EXPECT_GT(count_near(img, depth, cv::Vec3b(0, 0, 128), 40), depth.area() / 3);
  // The map (360 x 360 at (0, 530)): the chosen trajectory in magenta, obstacles, the vehicle.
  const cv::Rect map(0, 530, 360, 360);
  EXPECT_GT(count_near(img, map, cv::Vec3b(255, 0, 255), 60), 60);     // 5 m at 12 px/m, 2 px wide
  EXPECT_GT(count_near(img, map, cv::Vec3b(200, 200, 200), 30), 8);    // mean obstacles
  EXPECT_GT(count_near(img, map, cv::Vec3b(0, 255, 255), 60), 20);     // the vehicle
  EXPECT_GT(count_near(img, map, cv::Vec3b(100, 100, 100), 20), 200);  // the library around it

  // Second load: the counter has advanced (new camera frames kept arriving in between).
  const auto again = run_chromium(browser + "--dump-dom " + url + "/", "", hung);
  if (hung) GTEST_SKIP() << "headless Chromium ran past 30 s in each of 5 tries (its virtual-time hang): counter not checked";
  ASSERT_EQ(again.exit_code, 0) << again.err;
  const long long second = frame_of(again);
  scene.stop();
  EXPECT_GT(first, 0);
  EXPECT_GT(second, first);
  EXPECT_EQ(viewer.stop(), 0) << viewer.log();
  fs::remove_all(dir);
}

}  // namespace
