// mav record / bag info / replay through real DDS participants on this test's domain: a
// recording holds every message byte for byte, an independent reader (@mcap/core, the npm
// registry's official one, with the machine's Node.js) reads it back whole, record -> replay ->
// record gives the same messages, and bad input (a pattern matching nothing, a cut file) is
// refused or reported with the byte offset.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <thread>

#include "dds_test_domain.hpp"
#include "mav_mcap/reader.hpp"
#include "mav_runtime/pubsub.hpp"
#include "mav_statePubSubTypes.h"
#include "process.hpp"
#include "sensor_msgsPubSubTypes.h"

namespace {

namespace fs = std::filesystem;
using mav::test::ChildProcess;
using mav::test::run_command;

std::string mav_cmd(const std::string& args) {
  return mav::test::bin_dir() + "/mav " + args + " --domain " + std::to_string(mav::test::test_domain_id());
}

std::string source_dir() {
  const char* d = std::getenv("MAV_SOURCE_DIR");
  return d ? d : ".";
}

/// Per topic, the recorded payloads in file order.
std::map<std::string, std::vector<std::vector<std::uint8_t>>> payloads(const std::string& path) {
  mav::mcap::Reader reader;
  reader.open(path);
  std::map<std::string, std::vector<std::vector<std::uint8_t>>> out;
  const auto report = reader.read_all([&](const mav::mcap::MessageView& m) {
    out[m.channel->topic].emplace_back(m.data.begin(), m.data.end());
  });
  EXPECT_TRUE(report.ok()) << path;
  return out;
}

/// Seeded samples on three topics, one of them keyed and reliable, one an image.
struct Publishers {
  explicit Publishers(mav::runtime::Participant& p)
      : imu(mav::runtime::make_publisher<sensor_msgs::msg::ImuPubSubType>(p, "rt/mav1/imu", "sensor")),
        image(mav::runtime::make_publisher<sensor_msgs::msg::ImagePubSubType>(p, "rt/mav1/camera/front/image_raw",
                                                                              "sensor")),
        state(mav::runtime::make_publisher<mav::msg::VehicleStatePubSubType>(p, "rt/mav1/state", "state")) {}

  /// 1 s at 200 Hz (IMU), 50 Hz (state), 15 Hz (64x48 image).
  void publish_one_second(std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int k = 0; k < 200; ++k) {
      sensor_msgs::msg::Imu m;
      m.header().stamp().sec(k / 200);
      m.header().stamp().nanosec(static_cast<std::uint32_t>((k % 200) * 5'000'000));
      m.angular_velocity().x(u(rng));
      m.linear_acceleration().z(9.81 + u(rng));
      imu.publish(m);
      if (k % 4 == 0) {
        mav::msg::VehicleState s;
        s.vehicle_id("mav1");
        s.header().t_ns(static_cast<std::int64_t>(k) * 5'000'000);
        s.pos_w_m({u(rng), u(rng), 1.5});
        s.valid(true);
        state.publish(s);
      }
      if (k % 13 == 0) {
        sensor_msgs::msg::Image img;
        img.width(64);
        img.height(48);
        img.encoding("mono8");
        img.step(64);
        std::vector<std::uint8_t> px(64 * 48);
        for (auto& b : px) b = static_cast<std::uint8_t>(rng() & 0xff);
        img.data(std::move(px));
        image.publish(img);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }

  mav::runtime::Publisher<sensor_msgs::msg::ImuPubSubType> imu;
  mav::runtime::Publisher<sensor_msgs::msg::ImagePubSubType> image;
  mav::runtime::Publisher<mav::msg::VehicleStatePubSubType> state;
};

class Bag : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mav_bag_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  /// Records what `publish` sends into `file` (mav record in a child process).
  void record(const std::string& file, const std::function<void()>& publish_while_recording,
              const std::function<bool()>& recorder_subscribed) {
    // --wait 0: no pattern check after a fixed discovery time (0.5 s found nothing on a loaded
    // machine and under ASan); the recorder takes topics as they appear, and the test waits
    // until it has matched them. The check itself is APatternMatchingNothing... below.
    ChildProcess rec(mav_cmd("record --out " + file + " --wait 0 --topics '/mav1/*'"), file + ".log");
    ASSERT_TRUE(mav::test::wait_until(recorder_subscribed, std::chrono::seconds(20))) << mav::test::slurp(file + ".log");
    publish_while_recording();
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    EXPECT_EQ(rec.stop(), 0) << mav::test::slurp(file + ".log");
  }

  fs::path dir_;
};

TEST_F(Bag, RecordHoldsEveryMessageAndReplayGivesThemBack) {
  mav::test::TestParticipant node("bag_test_publisher");
  Publishers pubs(node.participant());
  const std::string first = path("first.mcap"), second = path("second.mcap");
  record(first, [&] { pubs.publish_one_second(7); },
         [&] {
           return pubs.imu.matched_subscribers() > 0 && pubs.image.matched_subscribers() > 0 &&
                  pubs.state.matched_subscribers() > 0;
         });

  // mav bag info: every topic, its type and count.
  const auto info = run_command(mav::test::bin_dir() + "/mav bag info --json " + first);
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const auto j = nlohmann::json::parse(info.out);
  std::map<std::string, std::uint64_t> counts;
  std::map<std::string, std::string> types;
  for (const auto& t : j["topics"]) {
    counts[t["topic"]] = t["count"];
    types[t["topic"]] = t["type"];
  }
  EXPECT_EQ(counts["/mav1/imu"], 200u);
  EXPECT_EQ(counts["/mav1/state"], 50u);
  EXPECT_EQ(counts["/mav1/camera/front/image_raw"], 16u);
  EXPECT_EQ(types["/mav1/imu"], "sensor_msgs/msg/Imu");
  EXPECT_EQ(types["/mav1/state"], "mav/msg/VehicleState");
  EXPECT_TRUE(j["indexed"].get<bool>());

  // The independent reader: @mcap/core reads every schema and message.
  const std::string reader = source_dir() + "/tests/interop/mcap/read_mcap.mjs";
  ASSERT_TRUE(fs::exists(source_dir() + "/tests/interop/mcap/node_modules"))
      << "run tests/interop/mcap/install.sh (deploy/setup.sh does)";
  const auto node_out = run_command("node " + reader + " " + first);
  ASSERT_EQ(node_out.exit_code, 0) << node_out.err;
  const auto nj = nlohmann::json::parse(node_out.out);
  std::size_t node_messages = 0;
  for (const auto& [channel, n] : nj["message_counts"].items()) node_messages += n.get<std::size_t>();
  EXPECT_EQ(node_messages, 266u);
  bool idl_schemas = !nj["schemas"].empty();
  for (const auto& s : nj["schemas"]) idl_schemas = idl_schemas && s["encoding"] == "ros2idl";
  EXPECT_TRUE(idl_schemas);

  // Replay into a second recording: the same bytes on every topic. The recorder subscribes
  // first (to this test's publishers, still alive on the same topics), so that the replay's
  // writers meet readers that exist already rather than ones created on their discovery.
  ChildProcess rec(mav_cmd("record --out " + second + " --wait 0 --topics '/mav1/*'"), second + ".log");
  ASSERT_TRUE(mav::test::wait_until(
      [&] {
        return pubs.imu.matched_subscribers() > 0 && pubs.image.matched_subscribers() > 0 &&
               pubs.state.matched_subscribers() > 0;
      },
      std::chrono::seconds(20)))
      << mav::test::slurp(second + ".log");
  const auto replay = run_command(mav_cmd("replay " + first + " --wait 10 --json"));
  ASSERT_EQ(replay.exit_code, 0) << replay.err;
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_EQ(rec.stop(), 0) << mav::test::slurp(second + ".log");
  const auto rj = nlohmann::json::parse(replay.out);
  EXPECT_EQ(rj["messages"].get<std::uint64_t>(), 266u);
  const auto replayed = payloads(second), recorded = payloads(first);
  for (const auto& [topic, messages] : recorded) {
    const auto it = replayed.find(topic);
    ASSERT_TRUE(it != replayed.end()) << topic << " missing from the second recording";
    EXPECT_EQ(it->second.size(), messages.size()) << topic;
    for (std::size_t i = 0; i < std::min(messages.size(), it->second.size()); ++i) {
      EXPECT_TRUE(it->second[i] == messages[i]) << topic << ": message " << i << " differs";
    }
  }
  EXPECT_EQ(replayed.size(), recorded.size());
}

TEST_F(Bag, APatternMatchingNothingIsRefusedWithTheTopicsPresent) {
  mav::test::TestParticipant node("bag_test_publisher");
  Publishers pubs(node.participant());
  const auto r = run_command(mav_cmd("record --out " + path("none.mcap") + " --wait 1.5 --topics '/nope/*'"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("pattern '/nope/*' matches no topic"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("/mav1/imu"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("none.mcap")));
}

TEST_F(Bag, ACutFileIsReportedWithTheOffsetAndWhatIsBeforeItReplayed) {
  mav::test::TestParticipant node("bag_test_publisher");
  Publishers pubs(node.participant());
  const std::string whole = path("whole.mcap"), cut = path("cut.mcap");
  // Small chunks are not a flag of mav record; the IMU alone at 200 Hz fills several 1 MiB
  // chunks only in minutes, so the cut lands inside the one data chunk or the summary: either
  // way the reader must say where and keep what precedes it.
  record(whole, [&] {
    for (std::uint32_t s = 0; s < 2; ++s) pubs.publish_one_second(s);
  }, [&] { return pubs.imu.matched_subscribers() > 0; });
  const auto size = fs::file_size(whole);
  fs::copy_file(whole, cut);
  fs::resize_file(cut, size - 100);  // the footer and part of the summary are gone
  const auto info = run_command(mav::test::bin_dir() + "/mav bag info " + cut);
  EXPECT_EQ(info.exit_code, 1);
  EXPECT_NE(info.err.find("offset"), std::string::npos) << info.err;
  EXPECT_NE(info.out.find("/mav1/imu"), std::string::npos) << info.out;

  const auto unknown = run_command(mav_cmd("replay " + cut + " --topics '/other/*'"));
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("/mav1/imu"), std::string::npos) << unknown.err;
}

}  // namespace
