#include "dds_latency.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <algorithm>
#include <condition_variable>
#include <iostream>
#include <mutex>
#include <numeric>

#include "../src/loopback_transports.hpp"
#include "../src/qos_profiles.hpp"
#include "bench_messages.hpp"
#include "mav_runtime/pubsub.hpp"
#include "mav_statePubSubTypes.h"
#include "sensor_msgsPubSubTypes.h"

namespace mav::runtime::bench {

namespace dds = eprosima::fastdds::dds;

namespace {

constexpr const char* kProfile = "state";  // reliable keep-last-1: no loss, newest only
constexpr auto kRoundTripTimeout = std::chrono::seconds(2);

using Clock = std::chrono::steady_clock;

/// Sequence-number mailbox the pinging side waits on.
class Mailbox {
 public:
  void put(std::uint32_t seq) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      last_ = seq;
    }
    cv_.notify_all();
  }
  bool wait_for(std::uint32_t seq) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, kRoundTripTimeout, [&] { return last_ == seq; });
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::uint32_t last_ = 0xFFFFFFFF;
};

LatencyResult summarise(std::vector<double> rtt_us, std::size_t lost) {
  LatencyResult r;
  r.samples = rtt_us.size();
  r.lost = lost;
  if (rtt_us.empty()) return r;
  for (double& v : rtt_us) v *= 0.5;
  std::sort(rtt_us.begin(), rtt_us.end());
  auto pct = [&](double p) { return rtt_us[std::min(rtt_us.size() - 1, static_cast<std::size_t>(p * rtt_us.size()))]; };
  r.p50_us = pct(0.5);
  r.p90_us = pct(0.9);
  r.p99_us = pct(0.99);
  r.mean_us = std::accumulate(rtt_us.begin(), rtt_us.end(), 0.0) / rtt_us.size();
  return r;
}

/// Round-trip times in µs of one run, and how many timed out.
struct RunSamples {
  std::vector<double> rtt_us;
  std::size_t lost = 0;
};

template <class Send>
RunSamples ping_loop(const DdsLatencyOptions& o, Mailbox& mailbox, Send send) {
  std::vector<double> rtt_us;
  std::size_t lost = 0;
  for (std::uint32_t i = 0; i < o.warmup + o.samples; ++i) {
    const auto t0 = Clock::now();
    send(i);
    if (!mailbox.wait_for(i)) {
      ++lost;
      continue;
    }
    const double us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
    if (i >= o.warmup) rtt_us.push_back(us);
  }
  return {std::move(rtt_us), lost};
}

/// The four participants of one transport, created once and reused by every round: a process
/// that creates participants again and again runs out of the 32 unicast discovery slots per
/// domain that the loopback UDP set-up gives (participant ids are not reused within a process).
struct BenchParticipants {
  explicit BenchParticipants(const DdsLatencyOptions& o) {
    ParticipantOptions po;
    po.domain_id = o.domain_id;
    po.transport = o.transport;
    po.qos_file = o.qos_file;
    po.name = "bench_ping";
    ping = std::make_unique<Participant>(po, log, counters_ping);
    po.name = "bench_pong";
    pong = std::make_unique<Participant>(po, log, counters_pong);
    raw_ping = make_raw(o, "bench_ping_raw");
    raw_pong = make_raw(o, "bench_pong_raw");
  }
  ~BenchParticipants() {
    for (auto* p : {raw_ping, raw_pong}) {
      p->delete_contained_entities();
      dds::DomainParticipantFactory::get_instance()->delete_participant(p);
    }
  }
  static dds::DomainParticipant* make_raw(const DdsLatencyOptions& o, const std::string& name) {
    auto* factory = dds::DomainParticipantFactory::get_instance();
    dds::DomainParticipantQos pqos;
    factory->get_participant_qos_from_profile("wired", pqos);
    pqos.name(name);
    TransportRequest request;
    request.transport = o.transport;
    request.domain_id = o.domain_id;
    const auto probe_lock = apply_transport(request, pqos);
    return factory->create_participant(o.domain_id, pqos);
  }

  Logger log{LogLevel::kWarn};
  Counters counters_ping, counters_pong;
  std::unique_ptr<Participant> ping, pong;
  dds::DomainParticipant* raw_ping = nullptr;
  dds::DomainParticipant* raw_pong = nullptr;
};

/// Through mav::runtime: Publisher<T>, Subscriber<T> (validation hook set, as nodes use it).
template <class PubSubT>
RunSamples run_wrapper(const DdsLatencyOptions& o, BenchParticipants& bp, const std::string& name) {
  using M = typename PubSubT::type;
  const std::string ping_topic = "bench/" + name + "/ping", pong_topic = "bench/" + name + "/pong";
  Mailbox mailbox;
  auto accept_all = [](const M&) -> std::optional<std::string> { return std::nullopt; };
  auto echo_pub = make_publisher<PubSubT>(*bp.pong, pong_topic, kProfile);
  auto echo_sub = make_subscriber<PubSubT>(
      *bp.pong, ping_topic, kProfile, [&](const M& m, const ReceiveInfo&) { echo_pub.publish(m); }, accept_all);
  auto pub = make_publisher<PubSubT>(*bp.ping, ping_topic, kProfile);
  auto sub = make_subscriber<PubSubT>(
      *bp.ping, pong_topic, kProfile, [&](const M& m, const ReceiveInfo&) { mailbox.put(get_seq(m)); }, accept_all);
  pub.wait_for_subscribers(1, std::chrono::seconds(10));
  echo_pub.wait_for_subscribers(1, std::chrono::seconds(10));
  M message = make_message(static_cast<M*>(nullptr));
  RunSamples out = ping_loop(o, mailbox, [&](std::uint32_t i) {
    set_seq(message, i);
    pub.publish(message);
  });
  sub.reset();
  echo_sub.reset();
  return out;
}

/// The same exchange written directly against the Fast DDS API, as a node would without the runtime.
template <class PubSubT>
class RawEndpointPair : public dds::DataReaderListener {
 public:
  using M = typename PubSubT::type;
  RawEndpointPair(dds::DomainParticipant* participant, const std::string& in_topic, const std::string& out_topic,
                  std::function<void(const M&)> on_sample)
      : on_sample_(std::move(on_sample)), participant_(participant) {
    type_ = dds::TypeSupport(new PubSubT());
    type_.register_type(participant_);
    publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    out_ = participant_->create_topic(out_topic, type_.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    in_ = participant_->create_topic(in_topic, type_.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    writer_ = publisher_->create_datawriter_with_profile(out_, kProfile);
    dds::DataReaderQos rqos;
    subscriber_->get_datareader_qos_from_profile(kProfile, rqos);
    reader_ = subscriber_->create_datareader(in_, rqos, this);
  }
  ~RawEndpointPair() override {
    subscriber_->delete_datareader(reader_);
    publisher_->delete_datawriter(writer_);
    participant_->delete_subscriber(subscriber_);
    participant_->delete_publisher(publisher_);
    participant_->delete_topic(in_);
    participant_->delete_topic(out_);
  }
  void on_data_available(dds::DataReader* reader) override {
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) on_sample_(sample_);
    }
  }
  void write(const M& m) { writer_->write(const_cast<M*>(&m)); }
  bool wait_matched() {
    for (int i = 0; i < 1000; ++i) {
      dds::PublicationMatchedStatus s;
      writer_->get_publication_matched_status(s);
      if (s.current_count > 0) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }

 private:
  using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;
  std::function<void(const M&)> on_sample_;
  dds::DomainParticipant* participant_;
  dds::TypeSupport type_;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
  dds::Topic* in_ = nullptr;
  dds::Topic* out_ = nullptr;
  dds::DataWriter* writer_ = nullptr;
  dds::DataReader* reader_ = nullptr;
  M sample_;
};

template <class PubSubT>
RunSamples run_raw(const DdsLatencyOptions& o, BenchParticipants& bp, const std::string& name) {
  using M = typename PubSubT::type;
  const std::string ping_topic = "bench/" + name + "/ping_raw", pong_topic = "bench/" + name + "/pong_raw";
  Mailbox mailbox;
  std::unique_ptr<RawEndpointPair<PubSubT>> pong;
  pong = std::make_unique<RawEndpointPair<PubSubT>>(bp.raw_pong, ping_topic, pong_topic,
                                                    [&](const M& m) { pong->write(m); });
  RawEndpointPair<PubSubT> ping(bp.raw_ping, pong_topic, ping_topic, [&](const M& m) { mailbox.put(get_seq(m)); });
  ping.wait_matched();
  pong->wait_matched();
  M message = make_message(static_cast<M*>(nullptr));
  return ping_loop(o, mailbox, [&](std::uint32_t i) {
    set_seq(message, i);
    ping.write(message);
  });
}

template <class PubSubT>
void run_case(const DdsLatencyOptions& o, BenchParticipants& bp, const std::string& name, std::size_t bytes,
              std::vector<LatencyResult>& out) {
  // Raw and wrapper runs alternate (and swap order each round), so a busy moment of the machine
  // lands on both paths alike; each path's samples are pooled over the rounds.
  RunSamples raw, wrapper;
  for (std::size_t round = 0; round < o.rounds; ++round) {
    std::cerr << "bench dds: " << name << " over " << to_string(o.transport) << ", round " << round + 1 << "/"
              << o.rounds << std::endl;
    for (int k = 0; k < 2; ++k) {
      const bool do_raw = (k == 0) == (round % 2 == 0);
      // Fresh topics per run, so no endpoint of an earlier run can match.
      const std::string run_name = name + "/run" + std::to_string(round) + (do_raw ? "r" : "w");
      RunSamples s = do_raw ? run_raw<PubSubT>(o, bp, run_name) : run_wrapper<PubSubT>(o, bp, run_name);
      RunSamples& pool = do_raw ? raw : wrapper;
      pool.rtt_us.insert(pool.rtt_us.end(), s.rtt_us.begin(), s.rtt_us.end());
      pool.lost += s.lost;
    }
  }
  for (const char* path : {"raw", "wrapper"}) {
    RunSamples& pool = std::string(path) == "raw" ? raw : wrapper;
    LatencyResult r = summarise(std::move(pool.rtt_us), pool.lost);
    r.message = name;
    r.path = path;
    r.transport = std::string(to_string(o.transport));
    r.payload_bytes = bytes;
    out.push_back(r);
  }
}

}  // namespace

std::vector<LatencyResult> run_dds_latency(const DdsLatencyOptions& options) {
  disable_intraprocess_delivery();
  qos::load(options.qos_file.empty() ? qos::default_profiles_file() : options.qos_file);
  std::vector<LatencyResult> out;
  BenchParticipants participants(options);
  run_case<sensor_msgs::msg::ImagePubSubType>(options, participants, "image_640x480_mono8", 640 * 480, out);
  run_case<msg::VehicleStatePubSubType>(options, participants, "vehicle_state", sizeof(double) * 61, out);
  return out;
}

}  // namespace mav::runtime::bench
