// Erasure-coded frames (sharded_pubsub.hpp) between two real participants on the vehicle and
// base-station hosts over lossy-udp: every frame intact without loss; at 10 % datagram loss
// nearly every frame still arrives, byte for byte, where whole best-effort frames of the same
// size (~23 datagrams each) mostly do not; shards with a bad header are rejected and counted.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <random>
#include <thread>
#include <vector>

#include "mav_runtime/link_emulation.hpp"
#include "mav_runtime/participant.hpp"
#include "mav_runtime/sharded_pubsub.hpp"
#include "sensor_msgsPubSubTypes.h"

using namespace mav;

namespace {

int test_domain() { return 1 + static_cast<int>((::getpid() + 97) % 229); }
constexpr auto kMatchTimeout = std::chrono::seconds(30);
constexpr int kFrames = 60;
constexpr std::size_t kFrameBytes = 30000;

/// 1400 B datagrams as on the radio (the wireless participant); shard profiles as shipped.
const char* kQosXml = R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor><transport_id>radio</transport_id><type>UDPv4</type><maxMessageSize>1400</maxMessageSize></transport_descriptor>
    </transport_descriptors>
    <participant profile_name="radio">
      <rtps>
        <builtin><discovery_config>
          <initialAnnouncements><count>20</count><period><nanosec>50000000</nanosec></period></initialAnnouncements>
          <leaseDuration><sec>5</sec></leaseDuration><leaseAnnouncement><nanosec>500000000</nanosec></leaseAnnouncement>
        </discovery_config></builtin>
        <userTransports><transport_id>radio</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
    <data_writer profile_name="shards">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos></topic>
      <qos><reliability><kind>BEST_EFFORT</kind></reliability><publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing></qos>
    </data_writer>
    <data_reader profile_name="shards">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos></topic>
      <qos><reliability><kind>BEST_EFFORT</kind></reliability><data_sharing><kind>OFF</kind></data_sharing></qos>
    </data_reader>
  </profiles>
</dds>
)";

std::string qos_file() {
  static const std::string path = [] {
    const std::string p = ::testing::TempDir() + "/sharded_pubsub_qos_" + std::to_string(::getpid()) + ".xml";
    std::ofstream(p) << kQosXml;
    return p;
  }();
  return path;
}

std::vector<std::uint8_t> frame_bytes(int k) {
  std::mt19937 rng(1000 + k);
  std::vector<std::uint8_t> b(kFrameBytes);
  for (auto& v : b) v = static_cast<std::uint8_t>(rng());
  return b;
}

using Image = sensor_msgs::msg::CompressedImage;
using ImageType = sensor_msgs::msg::CompressedImagePubSubType;

class ShardedPair {
 public:
  explicit ShardedPair(const std::string& link_spec) {
    runtime::disable_intraprocess_delivery();
    runtime::ParticipantOptions o;
    o.domain_id = test_domain();
    o.qos_file = qos_file();
    o.participant_profile = "radio";
    o.transport = runtime::Transport::kLossyUdp;
    o.link = runtime::parse_link_spec(link_spec);
    o.name = "fec_vehicle";
    o.host = "vehicle";
    vehicle_ = std::make_unique<runtime::Participant>(o, log_, vehicle_counters);
    o.name = "fec_base";
    o.host = "base_station";
    o.link.seed += 1;
    base_ = std::make_unique<runtime::Participant>(o, log_, base_counters);
    const std::string topic = "rt/fec_test/" + link_spec;
    pub = runtime::make_sharded_publisher<ImageType>(*vehicle_, topic, "shards");
    sub = runtime::make_sharded_subscriber<ImageType>(
        *base_, topic, "shards",
        [this](const Image& m, const runtime::ReceiveInfo& info) {
          std::lock_guard<std::mutex> lock(mutex);
          frames[m.header().stamp().sec()] = m.data();
          latency_ms.push_back(1e-6 * static_cast<double>(info.receive_t_ns - info.source_t_ns));
        },
        [](const Image& m) -> std::optional<std::string> {
          if (m.format() != "test") return "format '" + m.format() + "'";
          return std::nullopt;
        });
  }
  // The endpoints go before their participants (ASan: the writer was deleted through a
  // participant freed already, members being destroyed in reverse order).
  ~ShardedPair() {
    sub.reset();
    pub = {};
    base_.reset();
    vehicle_.reset();
  }

  bool matched() const { return pub.wait_for_subscribers(1, kMatchTimeout) && sub.wait_for_publishers(1, kMatchTimeout); }

  void send_all(const std::string& format = "test") {
    for (int k = 0; k < kFrames; ++k) {
      Image m;
      m.header().stamp().sec(k);
      m.format(format);
      m.data(frame_bytes(k));
      ASSERT_TRUE(pub.publish(m));
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(500));  // what is still in flight arrives
  }

  std::size_t received() {
    std::lock_guard<std::mutex> lock(mutex);
    return frames.size();
  }

  runtime::Counters vehicle_counters, base_counters;
  std::mutex mutex;
  std::map<int, std::vector<std::uint8_t>> frames;
  std::vector<double> latency_ms;
  runtime::ShardedPublisher<ImageType> pub;
  runtime::ShardedSubscriber<ImageType> sub;

 private:
  runtime::Logger log_{runtime::LogLevel::kError};
  std::unique_ptr<runtime::Participant> vehicle_, base_;
};

}  // namespace

TEST(ShardedPubSub, EveryFrameArrivesIntactWithoutLoss) {
  ShardedPair pair("off");
  ASSERT_TRUE(pair.matched());
  pair.send_all();
  ASSERT_EQ(pair.received(), static_cast<std::size_t>(kFrames));
  for (const auto& [k, bytes] : pair.frames) EXPECT_EQ(bytes, frame_bytes(k)) << "frame " << k;
  const std::string t = runtime::shard_topic("rt/fec_test/off");
  EXPECT_EQ(pair.vehicle_counters.get(t + ".frames_sent").load(), static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(pair.base_counters.get(t + ".frames_completed").load(), static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(pair.base_counters.get(t + ".frames_recovered").load(), 0u);
}

TEST(ShardedPubSub, ParityRecoversFramesAtTenPercentLoss) {
  ShardedPair pair("loss=10,seed=5");
  ASSERT_TRUE(pair.matched());
  pair.send_all();
  // k = 27 data + 7 parity shards per frame: a frame is lost only when more than 7 of its 34
  // datagrams are (2 % at 10 %); whole frames of 23 fragments would arrive 0.9^23 = 9 % of the time.
  EXPECT_GE(pair.received(), static_cast<std::size_t>(kFrames * 0.9)) << pair.received() << " of " << kFrames;
  for (const auto& [k, bytes] : pair.frames) EXPECT_EQ(bytes, frame_bytes(k)) << "frame " << k;
  const std::string t = runtime::shard_topic("rt/fec_test/loss=10,seed=5");
  EXPECT_GT(pair.base_counters.get(t + ".frames_recovered").load(), 0u);  // parity did the work
  EXPECT_GT(pair.vehicle_counters.get("link.lost").load(), 0u);
}

TEST(ShardedPubSub, AFrameTheValidatorRefusesIsCountedNotDelivered) {
  ShardedPair pair("off");
  ASSERT_TRUE(pair.matched());
  pair.send_all("not-test");
  EXPECT_EQ(pair.received(), 0u);
  EXPECT_EQ(pair.base_counters.get(runtime::shard_topic("rt/fec_test/off") + ".frames_rejected").load(),
            static_cast<std::uint64_t>(kFrames));
}
