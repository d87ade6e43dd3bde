// Two real participants on different deploy hosts (vehicle -> base_station) over every transport,
// and what the emulated radio link does on lossy-udp: best effort loses about the loss rate,
// reliable still delivers everything, the delay shows in the latency, and a pair on one host
// is never emulated. One DDS domain per test process, its own QoS file (reliable keep-all, so
// "delivers all 200" is about the transport, not a history overwriting unacknowledged samples).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include "mav_runtime/link_emulation.hpp"
#include "mav_runtime/participant.hpp"
#include "mav_runtime/pubsub.hpp"
#include "mav_statePubSubTypes.h"

using namespace mav;
using runtime::Transport;

namespace {

int test_domain() { return 1 + static_cast<int>(::getpid() % 229); }

constexpr int kSamples = 200;
// Discovery across a 30 % lossy link took over 10 s in one CI run (the SPDP announcements are
// lost too); a slow match is not what these tests measure.
constexpr auto kMatchTimeout = std::chrono::seconds(30);

/// Reliable keep-all with a 100 ms heartbeat (repairs losses quickly), best effort keep-last-500,
/// and a participant that announces itself often at start (discovery crosses the lossy link too).
const char* kQosXml = R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="swap_test">
      <rtps>
        <builtin>
          <discovery_config>
            <initialAnnouncements><count>20</count><period><nanosec>50000000</nanosec></period></initialAnnouncements>
            <leaseDuration><sec>5</sec></leaseDuration>
            <leaseAnnouncement><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
    <data_writer profile_name="reliable">
      <topic><historyQos><kind>KEEP_ALL</kind></historyQos></topic>
      <qos><reliability><kind>RELIABLE</kind></reliability><publishMode><kind>SYNCHRONOUS</kind></publishMode></qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="reliable">
      <topic><historyQos><kind>KEEP_ALL</kind></historyQos></topic>
      <qos><reliability><kind>RELIABLE</kind></reliability></qos>
    </data_reader>
    <data_writer profile_name="best_effort">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>500</depth></historyQos></topic>
      <qos><reliability><kind>BEST_EFFORT</kind></reliability><publishMode><kind>SYNCHRONOUS</kind></publishMode></qos>
    </data_writer>
    <data_reader profile_name="best_effort">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>500</depth></historyQos></topic>
      <qos><reliability><kind>BEST_EFFORT</kind></reliability></qos>
    </data_reader>
  </profiles>
</dds>
)";

std::string qos_file() {
  static const std::string path = [] {
    const std::string p = ::testing::TempDir() + "/transport_swap_qos_" + std::to_string(::getpid()) + ".xml";
    std::ofstream(p) << kQosXml;
    return p;
  }();
  return path;
}

/// What the receiving side saw.
struct Received {
  std::mutex mutex;
  std::set<std::uint32_t> seqs;
  std::vector<double> latency_ms;
  std::size_t count() {
    std::lock_guard<std::mutex> lock(mutex);
    return seqs.size();
  }
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// A writer participant on `sender_host` and a reader participant on `receiver_host`, both
/// with the same link options, exchanging VehicleState samples numbered by header.seq.
class HostPair {
 public:
  HostPair(Transport transport, const std::string& link_spec, const std::string& profile,
           const std::string& sender_host = "vehicle", const std::string& receiver_host = "base_station") {
    runtime::disable_intraprocess_delivery();
    runtime::ParticipantOptions o;
    o.domain_id = test_domain();
    o.qos_file = qos_file();
    o.participant_profile = "swap_test";
    o.transport = transport;
    o.link = runtime::parse_link_spec(link_spec);
    o.name = "swap_sender";
    o.host = sender_host;
    sender_ = std::make_unique<runtime::Participant>(o, log_, sender_counters);
    o.name = "swap_receiver";
    o.host = receiver_host;
    receiver_ = std::make_unique<runtime::Participant>(o, log_, receiver_counters_);
    const std::string topic = "rt/swap_test/" + std::string(runtime::to_string(transport)) + "/" + profile;
    pub_ = runtime::make_publisher<msg::VehicleStatePubSubType>(*sender_, topic, profile);
    sub_ = runtime::make_subscriber<msg::VehicleStatePubSubType>(
        *receiver_, topic, profile, [this](const msg::VehicleState& m, const runtime::ReceiveInfo& info) {
          std::lock_guard<std::mutex> lock(received.mutex);
          received.seqs.insert(m.header().seq());
          received.latency_ms.push_back(static_cast<double>(info.receive_t_ns - info.source_t_ns) / 1e6);
        });
  }

  bool matched() const {
    return pub_.wait_for_subscribers(1, kMatchTimeout) && sub_.wait_for_publishers(1, kMatchTimeout);
  }

  /// Publishes kSamples samples `gap` apart.
  void publish_all(std::chrono::microseconds gap) {
    msg::VehicleState m;
    m.vehicle_id("mav1");
    m.valid(true);
    for (int i = 0; i < kSamples; ++i) {
      m.header().seq(static_cast<std::uint32_t>(i));
      ASSERT_TRUE(pub_.publish(m));
      std::this_thread::sleep_for(gap);
    }
  }

  bool wait_for(std::size_t count, std::chrono::seconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (received.count() < count) {
      if (std::chrono::steady_clock::now() >= deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return true;
  }

  Received received;
  runtime::Counters sender_counters;

 private:
  runtime::Logger log_{runtime::LogLevel::kWarn};
  runtime::Counters receiver_counters_;
  std::unique_ptr<runtime::Participant> sender_, receiver_;
  runtime::Publisher<msg::VehicleStatePubSubType> pub_;
  runtime::Subscriber<msg::VehicleStatePubSubType> sub_;
};

}  // namespace

class TransportSwap : public ::testing::TestWithParam<Transport> {};

TEST_P(TransportSwap, ReliableTopicDeliversEverySample) {
  // Fast DDS 2.9's TCP transport closes a socket while its own receive thread is still in recv()
  // on it: ThreadSanitizer reports that race inside the (stripped) library, where no suppression
  // can name it without hiding every race on a Fast DDS thread. The normal and ASan builds run
  // this case; no component uses TCP unless a deploy file asks for it.
  const char* sanitized = std::getenv("MAV_SANITIZED");
  if (GetParam() == Transport::kTcp && sanitized != nullptr && std::string(sanitized) == "thread") {
    GTEST_SKIP() << "TCP under ThreadSanitizer: a race inside Fast DDS's TCP transport";
  }
  HostPair pair(GetParam(), "off", "reliable");
  ASSERT_TRUE(pair.matched());
  pair.publish_all(std::chrono::microseconds(1000));
  ASSERT_TRUE(pair.wait_for(kSamples, std::chrono::seconds(10))) << pair.received.count() << " of " << kSamples;
  std::lock_guard<std::mutex> lock(pair.received.mutex);
  EXPECT_EQ(*pair.received.seqs.begin(), 0u);
  EXPECT_EQ(*pair.received.seqs.rbegin(), static_cast<std::uint32_t>(kSamples - 1));
  // A figure for the report, never asserted (a loaded machine is slow, not wrong).
  std::printf("[ figure   ] %s: latency p50 %.3f ms over %zu samples\n", std::string(runtime::to_string(GetParam())).c_str(),
              median(pair.received.latency_ms), pair.received.latency_ms.size());
}

INSTANTIATE_TEST_SUITE_P(AllTransports, TransportSwap,
                         ::testing::Values(Transport::kShm, Transport::kUdp, Transport::kTcp, Transport::kLossyUdp),
                         [](const auto& info) {
                           std::string name(runtime::to_string(info.param));
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

TEST(LossyLink, BestEffortLosesAboutTheLossRate) {
  HostPair pair(Transport::kLossyUdp, "loss=30,seed=3", "best_effort");
  ASSERT_TRUE(pair.matched());
  pair.publish_all(std::chrono::microseconds(2000));
  pair.wait_for(kSamples, std::chrono::seconds(1));  // whatever arrives, arrives within a second
  const double delivered = static_cast<double>(pair.received.count()) / kSamples;
  EXPECT_GE(delivered, 0.55);
  EXPECT_LE(delivered, 0.85);
  EXPECT_GT(pair.sender_counters.get("link.lost").load(), 0u);
  std::printf("[ figure   ] loss=30 best effort: %.1f %% delivered\n", 100.0 * delivered);
}

TEST(LossyLink, ReliableStillDeliversEverything) {
  HostPair pair(Transport::kLossyUdp, "loss=30,seed=4", "reliable");
  ASSERT_TRUE(pair.matched());
  pair.publish_all(std::chrono::microseconds(1000));
  EXPECT_TRUE(pair.wait_for(kSamples, std::chrono::seconds(15))) << pair.received.count() << " of " << kSamples;
  EXPECT_GT(pair.sender_counters.get("link.lost").load(), 0u);
}

TEST(LossyLink, DelayShowsInTheLatency) {
  HostPair pair(Transport::kLossyUdp, "delay_ms=50", "reliable");
  ASSERT_TRUE(pair.matched());
  pair.publish_all(std::chrono::microseconds(1000));
  ASSERT_TRUE(pair.wait_for(kSamples, std::chrono::seconds(10)));
  std::lock_guard<std::mutex> lock(pair.received.mutex);
  // A functional check of the delay, not a speed test: the median must include the 50 ms.
  EXPECT_GE(median(pair.received.latency_ms), 45.0);
  std::printf("[ figure   ] delay_ms=50: latency p50 %.3f ms\n", median(pair.received.latency_ms));
}

TEST(LossyLink, SameHostIsNeverEmulated) {
  HostPair pair(Transport::kLossyUdp, "loss=100", "reliable", "vehicle", "vehicle");
  ASSERT_TRUE(pair.matched());
  pair.publish_all(std::chrono::microseconds(500));
  // Everything arrives although the link loses every datagram: none of them crossed it. (The
  // announcements to the base station's ports did, and were lost: nobody listens there.)
  EXPECT_TRUE(pair.wait_for(kSamples, std::chrono::seconds(10))) << pair.received.count() << " of " << kSamples;
}

TEST(LossyLink, UnknownHostIsRefused) {
  runtime::Logger log(runtime::LogLevel::kWarn);
  runtime::Counters counters;
  runtime::ParticipantOptions o;
  o.domain_id = test_domain();
  o.transport = Transport::kLossyUdp;
  o.host = "groundstation";
  EXPECT_THROW(runtime::Participant(o, log, counters), std::invalid_argument);
}
