// DDS Security between real participants on this test's own loopback domain: the base station's
// trajectories reach the vehicle; a participant without credentials is neither heard nor shown
// the secured endpoints; a valid vehicle identity still cannot publish trajectories (its signed
// permissions do not grant it); damaged credentials stop a participant before it joins.
#include <unistd.h>

#include <atomic>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "dds_test_domain.hpp"
#include "mav_controlPubSubTypes.h"
#include "mav_mappingPubSubTypes.h"
#include "mav_planningPubSubTypes.h"
#include "mav_runtime/pubsub.hpp"
#include "mav_runtime/topics.hpp"
#include "mav_security/access_table.hpp"
#include "mav_security/init.hpp"
#include "mav_security/layout.hpp"
#include "sensor_msgsPubSubTypes.h"

using namespace mav;
using runtime::Stream;
namespace fs = std::filesystem;

namespace {

constexpr auto kMatchTimeout = std::chrono::seconds(20);  // authentication handshakes included

fs::path temp_dir(const std::string& name) {
  const fs::path p = fs::path(::testing::TempDir()) / ("mav_security_it_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

/// A participant (secured when `dir` is set) with the counters it reports into.
struct Node {
  Node(const std::string& name, const std::string& host, const fs::path& dir,
       runtime::Transport transport = runtime::Transport::kUdp) {
    runtime::disable_intraprocess_delivery();
    runtime::ParticipantOptions o;
    o.domain_id = test::test_domain_id();
    o.transport = transport;
    o.name = name;
    o.host = host;
    o.security_dir = dir.string();
    participant = std::make_unique<runtime::Participant>(o, log, counters);
  }
  runtime::Logger log{runtime::LogLevel::kWarn};
  runtime::Counters counters;
  std::unique_ptr<runtime::Participant> participant;
};

msg::Trajectory trajectory(std::int32_t index) {
  msg::Trajectory t;
  t.vehicle_id("mav1");
  t.library_index(index);
  t.points().resize(3);
  return t;
}

std::string construction_error(const std::string& host, const fs::path& dir) {
  try {
    Node n("refused", host, dir);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

class Security : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(temp_dir("set"));
    security::SecurityInitOptions o;
    o.out_dir = dir_->string();
    security::init_security(o);
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(*dir_, ec);
    delete dir_;
  }
  static const fs::path& dir() { return *dir_; }
  const std::string trajectory_topic = runtime::topic_name("mav1", Stream::kTrajectory);

 private:
  static fs::path* dir_;
};

fs::path* Security::dir_ = nullptr;

}  // namespace

TEST_F(Security, TheBaseStationsTrajectoriesReachTheVehicle) {
  Node vehicle("vehicle", "vehicle", dir());
  Node base("base_station", "base_station", dir());
  std::atomic<int> last_index{-1};
  auto sub = runtime::make_subscriber<msg::TrajectoryPubSubType>(
      *vehicle.participant, trajectory_topic, "command",
      [&](const msg::Trajectory& t, const runtime::ReceiveInfo&) { last_index = t.library_index(); });
  auto pub = runtime::make_publisher<msg::TrajectoryPubSubType>(*base.participant, trajectory_topic, "command");
  ASSERT_TRUE(pub.wait_for_subscribers(1, kMatchTimeout));
  ASSERT_TRUE(sub.wait_for_publishers(1, kMatchTimeout));
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(pub.publish(trajectory(40 + i)));
  EXPECT_TRUE(test::wait_until([&] { return last_index.load() == 44; }, std::chrono::seconds(10)));
  EXPECT_EQ(sub.received(), 5u);
}

TEST_F(Security, TheVehiclesEncryptedImagesReachTheBaseStationOverShm) {
  Node vehicle("vehicle", "vehicle", dir(), runtime::Transport::kShm);
  Node base("base_station", "base_station", dir(), runtime::Transport::kShm);
  const std::string topic = runtime::topic_name("mav1", Stream::kFrontImage);
  ASSERT_EQ(security::protection_for(topic).data, security::Protection::kEncrypt);
  std::atomic<std::uint64_t> bytes{0};
  auto sub = runtime::make_subscriber<sensor_msgs::msg::ImagePubSubType>(
      *base.participant, topic, "state",
      [&](const sensor_msgs::msg::Image& m, const runtime::ReceiveInfo&) { bytes = m.data().size(); });
  auto pub = runtime::make_publisher<sensor_msgs::msg::ImagePubSubType>(*vehicle.participant, topic, "state");
  ASSERT_TRUE(pub.wait_for_subscribers(1, kMatchTimeout));
  sensor_msgs::msg::Image image;
  image.width(640);
  image.height(480);
  image.step(640);
  image.encoding("mono8");
  image.data().assign(640 * 480, 7);
  ASSERT_TRUE(pub.publish(image));
  EXPECT_TRUE(test::wait_until([&] { return bytes.load() == 640u * 480u; }, std::chrono::seconds(10)));
}

TEST_F(Security, AParticipantWithoutCredentialsIsNotHeardAndSeesNothing) {
  Node vehicle("vehicle", "vehicle", dir());
  Node base("base_station", "base_station", dir());
  Node plain("intruder", "", "");
  auto sub = runtime::make_subscriber<msg::TrajectoryPubSubType>(*vehicle.participant, trajectory_topic, "command",
                                                                 [](const msg::Trajectory&, const runtime::ReceiveInfo&) {});
  auto secured_pub = runtime::make_publisher<msg::TrajectoryPubSubType>(*base.participant, trajectory_topic, "command");
  ASSERT_TRUE(sub.wait_for_publishers(1, kMatchTimeout));  // the secured pair works meanwhile

  // Discovery of the secured endpoints is encrypted: the intruder sees the participants' plain
  // announcements at most, never a topic (its own writer, made below, it is told about itself).
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  EXPECT_TRUE(plain.participant->discovered_topics().empty());

  auto forged = runtime::make_publisher<msg::TrajectoryPubSubType>(*plain.participant, trajectory_topic, "command");
  for (int i = 0; i < 1000; ++i) {
    forged.publish(trajectory(i % 78));
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_EQ(sub.received(), 0u);
  EXPECT_EQ(sub.matched_publishers(), 1u);  // the base station's writer only
  EXPECT_EQ(forged.matched_subscribers(), 0u);
  for (const auto& t : plain.participant->discovered_topics()) {
    EXPECT_EQ(t.readers, 0) << t.topic << ": the intruder discovered a secured reader";
  }
}

TEST_F(Security, AVehicleIdentityCannotPublishTrajectories) {
  Node vehicle("vehicle", "vehicle", dir());
  Node rogue("rogue", "vehicle", dir());  // valid identity, wrong role
  Node base("base_station", "base_station", dir());
  auto sub = runtime::make_subscriber<msg::TrajectoryPubSubType>(*vehicle.participant, trajectory_topic, "command",
                                                                 [](const msg::Trajectory&, const runtime::ReceiveInfo&) {});
  try {
    auto pub = runtime::make_publisher<msg::TrajectoryPubSubType>(*rogue.participant, trajectory_topic, "command");
    for (int i = 0; i < 100; ++i) pub.publish(trajectory(i));
    FAIL() << "a vehicle identity created a trajectory writer";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot create a writer on " + trajectory_topic), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("permission to publish"), std::string::npos) << e.what();
  }
  // Nor may the base station command attitudes, or the vehicle read the occupancy map.
  EXPECT_THROW(runtime::make_publisher<msg::AttitudeCommandPubSubType>(
                   *base.participant, runtime::topic_name("mav1", Stream::kAttitudeCommand), "command"),
               std::runtime_error);
  EXPECT_THROW(runtime::make_subscriber<msg::OccupancyMapPubSubType>(
                   *vehicle.participant, runtime::topic_name("mav1", Stream::kOccupancyMap), "bulk",
                   [](const msg::OccupancyMap&, const runtime::ReceiveInfo&) {}),
               std::runtime_error);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_EQ(sub.received(), 0u);
  EXPECT_EQ(sub.matched_publishers(), 0u);
}

TEST_F(Security, ATamperedGovernanceStopsTheParticipant) {
  const fs::path copy = temp_dir("tampered");
  fs::copy(dir(), copy, fs::copy_options::recursive);
  const fs::path governance = security::security_files(copy, "vehicle").governance;
  std::string text;
  {
    std::ifstream in(governance, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    text = s.str();
  }
  const auto at = text.find("<allow_unauthenticated_participants>false");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 41, "<allow_unauthenticated_participants>fals3");
  std::ofstream(governance, std::ios::binary) << text;
  const std::string e = construction_error("vehicle", copy);
  EXPECT_NE(e.find(governance.string() + ": signature does not verify"), std::string::npos) << e;
  fs::remove_all(copy);
}

TEST_F(Security, AnExpiredSetStopsTheParticipant) {
  const fs::path expired = temp_dir("expired");
  security::SecurityInitOptions o;
  o.out_dir = expired.string();
  o.hosts = {"vehicle"};
  const std::int64_t now = static_cast<std::int64_t>(std::time(nullptr));
  o.not_before_unix_s = now - 30 * 86400;
  o.not_after_unix_s = now - 86400;
  security::init_security(o);
  const std::string e = construction_error("vehicle", expired);
  EXPECT_NE(e.find("security: " + expired.string()), std::string::npos) << e;
  EXPECT_NE(e.find(".pem: certificate expired on"), std::string::npos) << e;
  EXPECT_NE(construction_error("sim", expired).find("sim/cert.pem: missing"), std::string::npos);
  fs::remove_all(expired);
}

TEST(SecurityTable, EveryStreamHasAPublishingHost) {
  // A stream added to the runtime's table without a row in the access table would be denied
  // to every host once security is on.
  for (const auto& info : runtime::stream_table()) {
    const std::string topic = runtime::topic_name("mav1", info.stream);
    bool published = false;
    for (const auto& row : security::host_access_table()) published = published || security::may_publish(row.host, topic);
    EXPECT_TRUE(published) << topic << " has no publishing host in mav_security's access table";
  }
}
