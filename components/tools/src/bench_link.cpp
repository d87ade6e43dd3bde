// `mav bench link`: what the radio link between the vehicle and the base station does to the
// system's streams (Sec. III, Fig. 2: the front camera's JPEG frames go down to the base station,
// the planned trajectory comes back up) under loss, delay, jitter and a rate cap, with Fast DDS's
// default QoS or the tuned profiles of config/qos/profiles.xml. Two participants of this process,
// one on host "vehicle" and one on "base_station", talk over lossy-udp with Fast DDS's
// in-process shortcut off, so every sample crosses the emulated link (link_emulation.hpp).
//
//   vehicle -> base_station: video   sensor_msgs/CompressedImage 640x480 JPEG, 15 Hz   ("video"):
//                                    tuned: erasure-coded shards (sharded_pubsub.hpp, --video fec);
//                                    default: one DDS sample per frame (--video whole)
//                            state   mav/VehicleState, 200 Hz (the estimator's rate)    ("state")
//                            status  mav/Heartbeat with 20 counters, 1 Hz               ("status")
//   base_station -> vehicle: command mav/Trajectory of 20 points, 15 Hz                 ("command")
//
// Per stream: delivered fraction (by header seq, or stamp for the image), latency = receive time
// - source timestamp (one clock: one process; a sharded frame: from its first shard's write to the
// moment it became decodable), payload bytes written. Per direction of the link: datagrams and
// their UDP payload bytes into it, lost on the air, tail-dropped at the rate cap's queue.
#include "bench_link.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <unordered_set>
#include <vector>

#include "mav_evaluation/percentiles.hpp"
#include "mav_files/atomic_file.hpp"
#include "mav_planningPubSubTypes.h"
#include "mav_runtime/link_emulation.hpp"
#include "mav_runtime/participant.hpp"
#include "mav_runtime/paths.hpp"
#include "mav_runtime/pubsub.hpp"
#include "mav_runtime/sharded_pubsub.hpp"
#include "mav_runtime/topics.hpp"
#include "mav_statePubSubTypes.h"
#include "mav_systemPubSubTypes.h"
#include "sensor_msgsPubSubTypes.h"
#include "stop_signal.hpp"

namespace mav::tools {

namespace {

struct LinkBenchFlags {
  std::string profile = "tuned";             // tuned: the QoS file's stream profiles; default: Fast DDS's
  std::string video = "";                    // whole | fec; "": fec with tuned, whole with default
  double parity_ratio = link_fec::FecOptions{}.parity_ratio;  // fec: parity shards per data shard
  std::string qos_file;                      // "" = <source>/config/qos/profiles.xml
  std::string participant_profile = "wireless";  // both runs: datagrams under the radio's MTU
  runtime::LinkEmulationOptions link = [] {
    runtime::LinkEmulationOptions o;
    o.delay_ms = 20.0;  // the figure conditions: 20 ms one way, 10 Mbit/s
    o.jitter_ms = 5.0;
    o.rate_mbps = 10.0;
    return o;
  }();
  double duration_s = 20.0;        // measured streaming time
  double drain_s = 1.0;            // after the last write: samples still in flight may arrive
  double match_timeout_s = 30.0;   // discovery crosses the lossy link too
  int domain_id = -1;              // -1: 1 + pid % 229, like the tests
  std::string vehicle = "linkbench";  // not a flight's "mav1": a flight on the same domain never matches
  double frame_kb = 50.0;          // JPEG size aimed at (1 kB = 1000 B)
  int jpeg_quality = 80;           // the sensors' setting (config/sensors/sim.yaml)
  double video_hz = 15.0;
  double command_hz = 15.0;
  double state_hz = 200.0;
  double status_hz = 1.0;
  bool json = false;
};

std::int64_t wall_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// ---------------------------------------------------------------------------------------------
// Video frames

/// Circular shift of the columns by `dx` (a camera panning over the scene).
cv::Mat roll_columns(const cv::Mat& image, int dx) {
  dx = ((dx % image.cols) + image.cols) % image.cols;
  if (dx == 0) return image.clone();
  cv::Mat out(image.size(), image.type());
  image.colRange(0, image.cols - dx).copyTo(out.colRange(dx, image.cols));
  image.colRange(image.cols - dx, image.cols).copyTo(out.colRange(0, dx));
  return out;
}

/// A forest-like 640x480 mono scene: sky and ground gradients, tree trunks with bark texture.
cv::Mat render_scene(std::uint64_t seed) {
  constexpr int kWidth = 640, kHeight = 480, kHorizon = 200;
  cv::Mat scene(kHeight, kWidth, CV_32FC1);
  for (int r = 0; r < kHeight; ++r) {
    const float v = r < kHorizon ? 200.0f - 30.0f * r / kHorizon : 95.0f - 35.0f * (r - kHorizon) / (kHeight - kHorizon);
    scene.row(r).setTo(v);
  }
  cv::RNG rng(seed);
  for (int i = 0; i < 45; ++i) {
    const int width = rng.uniform(6, 48);
    const int x0 = rng.uniform(0, kWidth - width);
    const int top = rng.uniform(0, kHorizon - 40);
    const float gray = static_cast<float>(rng.uniform(25, 115));
    const double bark_period_px = rng.uniform(3.0, 9.0);
    for (int x = x0; x < x0 + width; ++x) {
      const float bark = 12.0f * static_cast<float>(std::sin(2.0 * CV_PI * x / bark_period_px));
      scene(cv::Range(top, kHeight), cv::Range(x, x + 1)).setTo(gray + bark);
    }
  }
  cv::GaussianBlur(scene, scene, cv::Size(3, 3), 0.0);
  return scene;
}

std::vector<std::uint8_t> encode_frame(const cv::Mat& scene, int shift_px, double noise_sigma, std::uint64_t seed,
                                       int quality) {
  cv::Mat noisy = roll_columns(scene, shift_px);
  if (noise_sigma > 0.0) {
    cv::Mat noise(noisy.size(), CV_32FC1);
    cv::RNG rng(seed);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, noise_sigma);
    noisy += noise;
  }
  cv::Mat u8;
  noisy.convertTo(u8, CV_8UC1);
  std::vector<std::uint8_t> jpeg;
  cv::imencode(".jpg", u8, jpeg, {cv::IMWRITE_JPEG_QUALITY, quality});
  return jpeg;
}

/// `count` JPEG frames of the panning scene, the sensor noise bisected so that the first frame
/// encodes to about `target_bytes` (real camera frames of a textured forest at quality 80 are
/// tens of kB; the noise stands in for the texture detail a synthetic scene lacks).
std::vector<std::vector<std::uint8_t>> make_jpeg_frames(int count, double target_bytes, int quality,
                                                        std::uint64_t seed) {
  const cv::Mat scene = render_scene(seed);
  double lo = 0.0, hi = 64.0;
  for (int i = 0; i < 12; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double bytes = static_cast<double>(encode_frame(scene, 0, mid, seed, quality).size());
    (bytes < target_bytes ? lo : hi) = mid;
  }
  const double sigma = 0.5 * (lo + hi);
  std::vector<std::vector<std::uint8_t>> frames;
  for (int k = 0; k < count; ++k) frames.push_back(encode_frame(scene, 7 * k, sigma, seed + 1 + k, quality));
  return frames;
}

// ---------------------------------------------------------------------------------------------
// Messages

builtin_interfaces::msg::Time to_stamp(std::int64_t t_ns) {
  builtin_interfaces::msg::Time t;
  t.sec(static_cast<std::int32_t>(t_ns / 1'000'000'000LL));
  t.nanosec(static_cast<std::uint32_t>(t_ns % 1'000'000'000LL));
  return t;
}

std::int64_t from_stamp(const builtin_interfaces::msg::Time& t) {
  return static_cast<std::int64_t>(t.sec()) * 1'000'000'000LL + t.nanosec();
}

/// A planner trajectory as planner_node.cpp sends it: 20 points 0.1 s apart along a gentle arc at
/// 1.5 m/s, 1.5 m up.
msg::Trajectory make_trajectory(const std::string& vehicle, std::uint32_t seq, std::int64_t t_ns) {
  msg::Trajectory t;
  t.vehicle_id(vehicle);
  t.header().t_ns(t_ns);
  t.header().seq(seq);
  t.header().frame_id("world");
  t.start_t_ns(t_ns);
  t.perception_t_ns(t_ns - 80'000'000);
  t.library_index(static_cast<std::int32_t>(seq % 78));
  t.collision_cost(0.02f);
  t.goal_cost(12.5f);
  const double speed_mps = 1.5, yaw_rate_radps = 0.2;
  for (int i = 0; i < 20; ++i) {
    const double s = 0.1 * i;
    const double yaw = yaw_rate_radps * s;
    msg::TrajectoryPoint p;
    p.t_from_start_s(s);
    p.pos_w_m({speed_mps * s * std::cos(0.5 * yaw), speed_mps * s * std::sin(0.5 * yaw), 1.5});
    p.vel_w_mps({speed_mps * std::cos(yaw), speed_mps * std::sin(yaw), 0.0});
    p.yaw_rad(yaw);
    t.points().push_back(p);
  }
  return t;
}

msg::VehicleState make_state(const std::string& vehicle, std::uint32_t seq, std::int64_t t_ns) {
  msg::VehicleState s;
  s.vehicle_id(vehicle);
  s.header().t_ns(t_ns);
  s.header().seq(seq);
  s.header().frame_id("world");
  s.pos_w_m({0.01 * seq, 0.0, 1.5});
  s.vel_w_mps({1.5, 0.0, 0.0});
  s.height_agl_m(1.5);
  std::array<double, 49> cov{};
  for (int i = 0; i < 7; ++i) cov[static_cast<std::size_t>(8 * i)] = 0.01;
  s.covariance(cov);
  s.source(msg::STATE_IMU_PROPAGATED);
  s.valid(true);
  return s;
}

/// A component heartbeat as run_component() sends it: 20 counters named like the real ones.
msg::Heartbeat make_heartbeat(const std::string& vehicle, std::uint32_t seq, std::int64_t t_ns) {
  msg::Heartbeat h;
  h.vehicle_id(vehicle);
  h.component_name("state_estimator");
  h.header().t_ns(t_ns);
  h.header().seq(seq);
  h.state(msg::COMPONENT_RUNNING);
  h.uptime_ms(static_cast<std::uint64_t>(seq) * 1000);
  h.cpu_percent(23.5f);
  h.rss_bytes(48u << 20);
  const auto& table = runtime::stream_table();
  for (std::size_t i = 0; h.counters().size() < 20; ++i) {
    msg::Counter c;
    c.name(runtime::topic_name(vehicle, table[i % table.size()].stream) + (i < table.size() ? ".received" : ".sent"));
    c.value(1000 + 17 * seq + i);
    h.counters().push_back(c);
  }
  return h;
}

// ---------------------------------------------------------------------------------------------
// Tallies

struct StreamSummary {
  std::string name, direction, qos_profile, topic;
  std::uint64_t sent = 0, delivered = 0, refused = 0;
  double delivered_percent = 0.0;
  double p50_ms = NAN, p95_ms = NAN, p99_ms = NAN, max_ms = NAN;
  std::uint64_t payload_bytes = 0;
};

/// What one stream wrote and what of it arrived, by a per-sample key (header seq or stamp).
/// Keys are registered before the write, so a sample can never arrive before it is known.
class StreamTally {
 public:
  StreamTally(std::string name, std::string direction, std::string profile, std::string topic)
      : name_(std::move(name)), direction_(std::move(direction)), profile_(std::move(profile)),
        topic_(std::move(topic)) {}

  void before_write(std::int64_t key) {
    std::lock_guard<std::mutex> lock(mutex_);
    sent_.insert(key);
  }
  void after_write(std::int64_t key, bool ok, std::size_t payload_bytes) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (ok) {
      payload_bytes_ += payload_bytes;
    } else {
      sent_.erase(key);
      ++refused_;
    }
  }
  void on_receive(std::int64_t key, const runtime::ReceiveInfo& info) {
    if (!counting_.load(std::memory_order_relaxed)) return;
    std::lock_guard<std::mutex> lock(mutex_);
    if (sent_.count(key) == 0 || !received_.insert(key).second) return;  // unknown or a duplicate
    latency_ms_.push_back(1e-6 * static_cast<double>(info.receive_t_ns - info.source_t_ns));
  }
  const std::string& name() const { return name_; }
  void set_profile(std::string profile) { profile_ = std::move(profile); }
  /// Samples arriving after this are not counted (the drain time is over).
  void stop_counting() { counting_.store(false); }

  std::pair<std::uint64_t, std::uint64_t> progress() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return {sent_.size(), received_.size()};
  }

  StreamSummary summary() const {
    std::lock_guard<std::mutex> lock(mutex_);
    StreamSummary s;
    s.name = name_;
    s.direction = direction_;
    s.qos_profile = profile_;
    s.topic = topic_;
    s.sent = sent_.size();
    s.delivered = received_.size();
    s.refused = refused_;
    s.delivered_percent = s.sent > 0 ? 100.0 * static_cast<double>(s.delivered) / static_cast<double>(s.sent) : 0.0;
    if (!latency_ms_.empty()) {
      s.p50_ms = evaluation::percentile(latency_ms_, 0.50);
      s.p95_ms = evaluation::percentile(latency_ms_, 0.95);
      s.p99_ms = evaluation::percentile(latency_ms_, 0.99);
      s.max_ms = evaluation::percentile(latency_ms_, 1.0);
    }
    s.payload_bytes = payload_bytes_;
    return s;
  }

 private:
  std::string name_, direction_, profile_, topic_;
  mutable std::mutex mutex_;
  std::unordered_set<std::int64_t> sent_;
  std::unordered_set<std::int64_t> received_;
  std::vector<double> latency_ms_;
  std::uint64_t refused_ = 0;
  std::uint64_t payload_bytes_ = 0;
  std::atomic<bool> counting_{true};
};

/// Datagrams one participant's link emulation handled (its direction of the link).
struct LinkDirection {
  std::string name;
  std::uint64_t datagrams = 0, lost = 0, queue_drops = 0, bytes = 0;
};

struct LinkCounterRefs {
  std::atomic<std::uint64_t>* emulated;
  std::atomic<std::uint64_t>* lost;
  std::atomic<std::uint64_t>* queue_drops;
  std::atomic<std::uint64_t>* bytes;
  explicit LinkCounterRefs(runtime::Counters& c)
      : emulated(&c.get("link.emulated")), lost(&c.get("link.lost")), queue_drops(&c.get("link.queue_drops")),
        bytes(&c.get("link.bytes")) {}
  LinkDirection read(const std::string& name) const {
    return {name, emulated->load(), lost->load(), queue_drops->load(), bytes->load()};
  }
};

LinkDirection minus(const LinkDirection& a, const LinkDirection& b) {
  return {a.name, a.datagrams - b.datagrams, a.lost - b.lost, a.queue_drops - b.queue_drops, a.bytes - b.bytes};
}

// ---------------------------------------------------------------------------------------------
// QoS files

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("bench link: cannot read the QoS file " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Every `<tag ...>...</tag>` element of `xml` (outside comments), verbatim.
std::vector<std::string> elements(const std::string& xml, const std::string& tag) {
  std::vector<std::string> out;
  const std::string open = "<" + tag, close = "</" + tag + ">";
  std::size_t pos = 0;
  while ((pos = xml.find(open, pos)) != std::string::npos) {
    const char after = pos + open.size() < xml.size() ? xml[pos + open.size()] : '\0';
    const std::size_t comment = xml.rfind("<!--", pos);
    const bool in_comment = comment != std::string::npos && xml.find("-->", comment) > pos;
    if (in_comment || (after != ' ' && after != '>')) {
      pos += open.size();
      continue;
    }
    const std::size_t end = xml.find(close, pos);
    if (end == std::string::npos) break;
    out.push_back(xml.substr(pos, end + close.size() - pos));
    pos = end + close.size();
  }
  return out;
}

constexpr const char* kDefaultProfile = "fastdds_default";

/// A profiles file with the participant profiles (and their transports) of `tuned_file`, so the
/// default run has the same participant and transport, and one endpoint profile that spells out
/// Fast DDS 2.9's own defaults (DataWriterQos(): reliable, transient local, keep last 1,
/// synchronous, no flow controller, 3 s heartbeat; DataReaderQos(): best effort, volatile,
/// keep last 1). A reliable writer matched with a best-effort reader talks best effort.
std::string default_profiles_xml(const std::string& tuned_file) {
  const std::string tuned = read_text(tuned_file);
  const auto participants = elements(tuned, "participant");
  if (participants.empty()) throw std::runtime_error("bench link: no <participant> profile in " + tuned_file);
  std::string xml =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<dds xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\">\n  <profiles>\n";
  for (const auto& t : elements(tuned, "transport_descriptors")) xml += "    " + t + "\n";
  for (const auto& p : participants) xml += "    " + p + "\n";
  xml += std::string("    <data_writer profile_name=\"") + kDefaultProfile +
         "\">\n"
         "      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>\n"
         "      <qos>\n"
         "        <reliability><kind>RELIABLE</kind></reliability>\n"
         "        <durability><kind>TRANSIENT_LOCAL</kind></durability>\n"
         "        <publishMode><kind>SYNCHRONOUS</kind></publishMode>\n"
         "      </qos>\n"
         "    </data_writer>\n"
         "    <data_reader profile_name=\"" +
         kDefaultProfile +
         "\">\n"
         "      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>\n"
         "      <qos>\n"
         "        <reliability><kind>BEST_EFFORT</kind></reliability>\n"
         "        <durability><kind>VOLATILE</kind></durability>\n"
         "      </qos>\n"
         "    </data_reader>\n  </profiles>\n</dds>\n";
  return xml;
}

/// Removes the generated file when the run ends, however it ends.
struct TempFile {
  std::string path;
  ~TempFile() {
    if (!path.empty()) {
      std::error_code ec;
      std::filesystem::remove(path, ec);
    }
  }
};

// ---------------------------------------------------------------------------------------------
// The run

/// Calls `write(k)` at start + k / rate_hz until `end` or `stop`.
std::thread periodic_writer(double rate_hz, std::chrono::steady_clock::time_point start,
                            std::chrono::steady_clock::time_point end, const std::atomic<bool>& stop,
                            std::function<void(std::uint32_t)> write) {
  return std::thread([=, &stop, write = std::move(write)] {
    const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(1.0 / rate_hz));
    for (std::uint32_t k = 0;; ++k) {
      const auto due = start + k * period;
      if (due >= end || stop.load()) return;
      std::this_thread::sleep_until(due);
      write(k);
    }
  });
}

std::string fmt_ms(double v) {
  if (std::isnan(v)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}

nlohmann::ordered_json num_or_null(double v) { return std::isnan(v) ? nlohmann::ordered_json() : nlohmann::ordered_json(v); }

int run_link_bench(const LinkBenchFlags& flags) {
  flags.link.validate();
  if (flags.profile != "tuned" && flags.profile != "default") {
    throw std::invalid_argument("bench link: --profile must be tuned|default, got '" + flags.profile + "'");
  }
  StopSignal stop_signal;  // before any DDS thread exists, so all of them inherit the mask
  const int domain = flags.domain_id >= 0 ? flags.domain_id : 1 + static_cast<int>(::getpid() % 229);
  const std::string tuned_file =
      flags.qos_file.empty() ? runtime::source_dir() + "/config/qos/profiles.xml" : flags.qos_file;

  TempFile default_file;
  std::string qos_file = tuned_file;
  if (flags.profile == "default") {
    default_file.path = (std::filesystem::temp_directory_path() /
                         ("mav_bench_link_default_" + std::to_string(::getpid()) + ".xml"))
                            .string();
    files::write_file_atomically(default_file.path, default_profiles_xml(tuned_file));
    qos_file = default_file.path;
  }
  auto profile_of = [&](runtime::Stream s) {
    return flags.profile == "default" ? std::string(kDefaultProfile) : std::string(runtime::stream_info(s).qos_profile);
  };

  const std::string video_mode = !flags.video.empty() ? flags.video : flags.profile == "tuned" ? "fec" : "whole";
  const int frame_count = 30;
  std::cerr << "bench link: encoding " << frame_count << " 640x480 JPEG frames (quality " << flags.jpeg_quality
            << ", about " << flags.frame_kb << " kB)..." << std::endl;
  const auto frames = make_jpeg_frames(frame_count, 1000.0 * flags.frame_kb, flags.jpeg_quality, flags.link.seed);
  double frame_bytes_mean = 0.0;
  for (const auto& f : frames) frame_bytes_mean += static_cast<double>(f.size()) / frames.size();

  runtime::disable_intraprocess_delivery();
  runtime::Logger log(runtime::LogLevel::kWarn);
  runtime::Counters vehicle_counters, base_counters;
  auto options_for = [&](const std::string& host, std::uint64_t seed_offset) {
    runtime::ParticipantOptions o;
    o.domain_id = domain;
    o.qos_file = qos_file;
    o.participant_profile = flags.participant_profile;
    o.transport = runtime::Transport::kLossyUdp;
    o.name = "mav bench link " + host;
    o.host = host;
    o.link = flags.link;
    o.link.seed = flags.link.seed + seed_offset;  // the two directions lose independently
    return o;
  };
  auto vehicle = std::make_unique<runtime::Participant>(options_for("vehicle", 0), log, vehicle_counters);
  auto base = std::make_unique<runtime::Participant>(options_for("base_station", 1), log, base_counters);
  const LinkCounterRefs vehicle_link(vehicle_counters), base_link(base_counters);

  using runtime::Stream;
  const std::string v2b = "vehicle->base_station", b2v = "base_station->vehicle";
  const std::string video_topic = runtime::topic_name(flags.vehicle, Stream::kFrontCompressed);
  const std::string state_topic = runtime::topic_name(flags.vehicle, Stream::kState);
  const std::string status_topic = runtime::topic_name(flags.vehicle, Stream::kHeartbeat);
  const std::string command_topic = runtime::topic_name(flags.vehicle, Stream::kTrajectory);
  StreamTally video("video", v2b, profile_of(Stream::kFrontCompressed), video_topic);
  StreamTally state("state", v2b, profile_of(Stream::kState), state_topic);
  StreamTally status("status", v2b, profile_of(Stream::kHeartbeat), status_topic);
  StreamTally command("command", b2v, profile_of(Stream::kTrajectory), command_topic);

  // Whole: one DDS sample per frame (fragmented by Fast DDS); fec: erasure-coded shards.
  const bool fec = video_mode == "fec";
  link_fec::FecOptions fec_options;
  fec_options.parity_ratio = flags.parity_ratio;
  fec_options.validate();
  const std::string video_profile =
      flags.profile == "default" ? std::string(kDefaultProfile) : fec ? std::string("video_fec") : profile_of(Stream::kFrontCompressed);
  video.set_profile(video_profile + (fec ? " (fec)" : ""));
  runtime::Publisher<sensor_msgs::msg::CompressedImagePubSubType> video_whole_pub;
  runtime::ShardedPublisher<sensor_msgs::msg::CompressedImagePubSubType> video_fec_pub;
  if (fec) {
    video_fec_pub = runtime::make_sharded_publisher<sensor_msgs::msg::CompressedImagePubSubType>(
        *vehicle, video_topic, video_profile, fec_options);
  } else {
    video_whole_pub = runtime::make_publisher<sensor_msgs::msg::CompressedImagePubSubType>(*vehicle, video_topic, video_profile);
  }
  auto video_publish = [&](const sensor_msgs::msg::CompressedImage& m) {
    return fec ? video_fec_pub.publish(m) : video_whole_pub.publish(m);
  };
  auto video_subscribers = [&] { return fec ? video_fec_pub.matched_subscribers() : video_whole_pub.matched_subscribers(); };
  auto state_pub = runtime::make_publisher<msg::VehicleStatePubSubType>(*vehicle, state_topic, profile_of(Stream::kState));
  auto status_pub =
      runtime::make_publisher<msg::HeartbeatPubSubType>(*vehicle, status_topic, profile_of(Stream::kHeartbeat));
  auto command_pub =
      runtime::make_publisher<msg::TrajectoryPubSubType>(*base, command_topic, profile_of(Stream::kTrajectory));

  auto on_video = [&](const sensor_msgs::msg::CompressedImage& m, const runtime::ReceiveInfo& info) {
    video.on_receive(from_stamp(m.header().stamp()), info);
  };
  runtime::Subscriber<sensor_msgs::msg::CompressedImagePubSubType> video_whole_sub;
  runtime::ShardedSubscriber<sensor_msgs::msg::CompressedImagePubSubType> video_fec_sub;
  if (fec) {
    video_fec_sub = runtime::make_sharded_subscriber<sensor_msgs::msg::CompressedImagePubSubType>(*base, video_topic,
                                                                                                 video_profile, on_video);
  } else {
    video_whole_sub =
        runtime::make_subscriber<sensor_msgs::msg::CompressedImagePubSubType>(*base, video_topic, video_profile, on_video);
  }
  auto video_publishers = [&] { return fec ? video_fec_sub.matched_publishers() : video_whole_sub.matched_publishers(); };
  auto state_sub = runtime::make_subscriber<msg::VehicleStatePubSubType>(
      *base, state_topic, profile_of(Stream::kState),
      [&](const msg::VehicleState& m, const runtime::ReceiveInfo& info) { state.on_receive(m.header().seq(), info); });
  auto status_sub = runtime::make_subscriber<msg::HeartbeatPubSubType>(
      *base, status_topic, profile_of(Stream::kHeartbeat),
      [&](const msg::Heartbeat& m, const runtime::ReceiveInfo& info) { status.on_receive(m.header().seq(), info); });
  auto command_sub = runtime::make_subscriber<msg::TrajectoryPubSubType>(
      *vehicle, command_topic, profile_of(Stream::kTrajectory),
      [&](const msg::Trajectory& m, const runtime::ReceiveInfo& info) { command.on_receive(m.header().seq(), info); });

  std::cerr << "bench link: profile " << flags.profile << ", link " << runtime::to_link_spec(flags.link)
            << ", domain " << domain << ": waiting for discovery across the link..." << std::endl;
  const auto match_timeout = std::chrono::milliseconds(static_cast<long>(1000.0 * flags.match_timeout_s));
  const auto wait_until = [&](const std::function<bool()>& ok) {
    const auto deadline = std::chrono::steady_clock::now() + match_timeout;
    while (!ok()) {
      if (std::chrono::steady_clock::now() >= deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return true;
  };
  const bool matched = wait_until([&] { return video_subscribers() >= 1; }) &&
                       wait_until([&] { return video_publishers() >= 1; }) &&
                       state_pub.wait_for_subscribers(1, match_timeout) && state_sub.wait_for_publishers(1, match_timeout) &&
                       status_pub.wait_for_subscribers(1, match_timeout) && status_sub.wait_for_publishers(1, match_timeout) &&
                       command_pub.wait_for_subscribers(1, match_timeout) && command_sub.wait_for_publishers(1, match_timeout);
  if (!matched) {
    std::cerr << "bench link: the endpoints did not discover each other within " << flags.match_timeout_s
              << " s (--match-timeout) across link " << runtime::to_link_spec(flags.link) << std::endl;
    return 1;
  }

  const LinkDirection v0 = vehicle_link.read(v2b), b0 = base_link.read(b2v);
  std::atomic<bool> stop{false};
  const auto start = std::chrono::steady_clock::now() + std::chrono::milliseconds(100);
  const auto end = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                               std::chrono::duration<double>(flags.duration_s));
  std::vector<std::thread> writers;
  writers.push_back(periodic_writer(flags.video_hz, start, end, stop, [&](std::uint32_t k) {
    sensor_msgs::msg::CompressedImage m;
    const std::int64_t t_ns = wall_now_ns();
    m.header().stamp(to_stamp(t_ns));
    m.header().frame_id("cam_front");
    m.format("mono8; jpeg compressed ");
    m.data(frames[k % frames.size()]);
    video.before_write(t_ns);
    video.after_write(t_ns, video_publish(m), sensor_msgs::msg::CompressedImage::getCdrSerializedSize(m));
  }));
  writers.push_back(periodic_writer(flags.state_hz, start, end, stop, [&](std::uint32_t k) {
    const msg::VehicleState m = make_state(flags.vehicle, k, wall_now_ns());
    state.before_write(k);
    state.after_write(k, state_pub.publish(m), msg::VehicleState::getCdrSerializedSize(m));
  }));
  writers.push_back(periodic_writer(flags.status_hz, start, end, stop, [&](std::uint32_t k) {
    const msg::Heartbeat m = make_heartbeat(flags.vehicle, k, wall_now_ns());
    status.before_write(k);
    status.after_write(k, status_pub.publish(m), msg::Heartbeat::getCdrSerializedSize(m));
  }));
  writers.push_back(periodic_writer(flags.command_hz, start, end, stop, [&](std::uint32_t k) {
    const msg::Trajectory m = make_trajectory(flags.vehicle, k, wall_now_ns());
    command.before_write(k);
    command.after_write(k, command_pub.publish(m), msg::Trajectory::getCdrSerializedSize(m));
  }));

  auto progress_line = [&](const char* what) {
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::fprintf(stderr, "bench link: %-9s %5.1f/%.0f s", what, std::max(0.0, t), flags.duration_s);
    for (const StreamTally* s : {&video, &command, &state, &status}) {
      const auto [sent, got] = s->progress();
      std::fprintf(stderr, "  %s %llu/%llu", s->name().c_str(), static_cast<unsigned long long>(got),
                   static_cast<unsigned long long>(sent));
    }
    std::fprintf(stderr, "\n");
  };
  const bool interrupted = stop_signal.run(std::chrono::seconds(1), std::chrono::duration<double>(flags.duration_s + 0.1),
                                           [&] {
                                             progress_line("streaming");
                                             return true;
                                           });
  stop = true;
  for (auto& w : writers) w.join();
  if (!interrupted) {
    stop_signal.run(std::chrono::duration<double>(flags.drain_s), std::chrono::duration<double>(flags.drain_s),
                    [] { return true; });
  }
  for (StreamTally* s : {&video, &command, &state, &status}) s->stop_counting();
  progress_line("done");
  const LinkDirection v_link = minus(vehicle_link.read(v2b), v0), b_link = minus(base_link.read(b2v), b0);

  // Readers first: after reset() no callback runs into the tallies, then the writers, then the
  // participants (each one's own endpoints must be gone before it is).
  video_whole_sub.reset();
  video_fec_sub.reset();
  state_sub.reset();
  status_sub.reset();
  command_sub.reset();
  video_whole_pub = {};
  video_fec_pub = {};
  state_pub = {};
  status_pub = {};
  command_pub = {};
  base.reset();
  vehicle.reset();

  const std::vector<StreamSummary> rows = {video.summary(), command.summary(), state.summary(), status.summary()};
  const double measured_s = flags.duration_s;
  if (flags.json) {
    nlohmann::ordered_json out;
    out["profile"] = flags.profile;
    out["qos_file"] = tuned_file;
    out["participant_profile"] = flags.participant_profile;
    out["video"] = video_mode;
    if (video_mode == "fec") out["parity_ratio"] = flags.parity_ratio;
    out["link"] = runtime::to_link_spec(flags.link);
    out["duration_s"] = measured_s;
    out["interrupted"] = interrupted;
    out["frame_bytes_mean"] = frame_bytes_mean;
    out["streams"] = nlohmann::ordered_json::array();
    for (const auto& r : rows) {
      out["streams"].push_back({{"stream", r.name},
                                {"direction", r.direction},
                                {"qos_profile", r.qos_profile},
                                {"topic", r.topic},
                                {"sent", r.sent},
                                {"delivered", r.delivered},
                                {"refused", r.refused},
                                {"delivered_percent", r.delivered_percent},
                                {"latency_p50_ms", num_or_null(r.p50_ms)},
                                {"latency_p95_ms", num_or_null(r.p95_ms)},
                                {"latency_p99_ms", num_or_null(r.p99_ms)},
                                {"latency_max_ms", num_or_null(r.max_ms)},
                                {"payload_bytes", r.payload_bytes}});
    }
    out["link_datagrams"] = nlohmann::ordered_json::array();
    for (const auto& d : {v_link, b_link}) {
      out["link_datagrams"].push_back(
          {{"direction", d.name}, {"datagrams", d.datagrams}, {"lost", d.lost}, {"queue_drops", d.queue_drops},
           {"bytes_on_wire", d.bytes}, {"mbit_per_s_on_wire", 8e-6 * static_cast<double>(d.bytes) / measured_s}});
    }
    std::cout << out.dump(2) << std::endl;
    return interrupted ? 130 : 0;
  }
  std::printf("bench link: profile %s, video %s, link %s, %.0f s, JPEG frames %.1f kB mean\n", flags.profile.c_str(),
              video_mode.c_str(), runtime::to_link_spec(flags.link).c_str(), measured_s, frame_bytes_mean / 1000.0);
  std::printf("%-8s %-22s %-16s %6s %6s %8s %8s %8s %8s %8s %9s\n", "stream", "direction", "qos profile", "sent",
              "got", "deliv %", "p50 ms", "p95 ms", "p99 ms", "max ms", "Mbit/s");
  for (const auto& r : rows) {
    std::printf("%-8s %-22s %-16s %6llu %6llu %8.1f %8s %8s %8s %8s %9.2f\n", r.name.c_str(), r.direction.c_str(),
                r.qos_profile.c_str(), static_cast<unsigned long long>(r.sent),
                static_cast<unsigned long long>(r.delivered), r.delivered_percent, fmt_ms(r.p50_ms).c_str(),
                fmt_ms(r.p95_ms).c_str(), fmt_ms(r.p99_ms).c_str(), fmt_ms(r.max_ms).c_str(),
                8e-6 * static_cast<double>(r.payload_bytes) / measured_s);
  }
  for (const auto& d : {v_link, b_link}) {
    std::printf("link %-22s %8llu datagrams (%.2f Mbit/s of UDP payload) into the link, %llu lost on the air, %llu "
                "dropped at the rate cap's queue\n",
                d.name.c_str(), static_cast<unsigned long long>(d.datagrams), 8e-6 * static_cast<double>(d.bytes) / measured_s,
                static_cast<unsigned long long>(d.lost), static_cast<unsigned long long>(d.queue_drops));
  }
  std::printf("Mbit/s per stream = sample payload (CDR) written; on the link: every datagram's UDP payload (RTPS "
              "headers, fragments, parity, repairs, acknowledgements, discovery)\n");
  return interrupted ? 130 : 0;
}

}  // namespace

void register_link_benchmark(CLI::App& bench) {
  auto flags = std::make_shared<LinkBenchFlags>();
  CLI::App* cmd = bench.add_subcommand(
      "link", "JPEG video, trajectory commands, state and heartbeats across the emulated vehicle-base station link");
  cmd->add_option("--profile", flags->profile, "tuned: the QoS file's stream profiles; default: Fast DDS's defaults")
      ->check(CLI::IsMember({"tuned", "default"}))
      ->capture_default_str();
  cmd->add_option("--video", flags->video,
                  "whole: one DDS sample per frame; fec: erasure-coded shards of one datagram each (default: fec "
                  "with tuned, whole with default)")
      ->check(CLI::IsMember({"whole", "fec"}));
  cmd->add_option("--parity", flags->parity_ratio, "fec: parity shards per data shard")
      ->check(CLI::Range(0.0, 4.0))
      ->capture_default_str();
  cmd->add_option("--loss", flags->link.loss_percent, "datagrams lost on the air, percent")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  cmd->add_option("--burst", flags->link.burst, "mean loss-burst length in datagrams (1: independent loss)")
      ->check(CLI::Range(1.0, 1000.0))
      ->capture_default_str();
  cmd->add_option("--delay-ms", flags->link.delay_ms, "one-way delay, ms")->check(CLI::Range(0.0, 10000.0))
      ->capture_default_str();
  cmd->add_option("--jitter-ms", flags->link.jitter_ms, "delay jitter (uniform +-), ms, at most the delay")
      ->check(CLI::Range(0.0, 10000.0))
      ->capture_default_str();
  cmd->add_option("--rate-mbps", flags->link.rate_mbps, "link rate cap, Mbit/s (0: none)")
      ->check(CLI::Range(0.0, 100000.0))
      ->capture_default_str();
  cmd->add_option("--seed", flags->link.seed, "seed of the loss and jitter draws")->capture_default_str();
  cmd->add_option("--duration", flags->duration_s, "streaming time, s")->check(CLI::Range(1.0, 3600.0))
      ->capture_default_str();
  cmd->add_option("--drain", flags->drain_s, "time after the last write that late samples may still arrive, s")
      ->check(CLI::Range(0.0, 60.0))
      ->capture_default_str();
  cmd->add_option("--match-timeout", flags->match_timeout_s, "discovery across the link must finish within, s")
      ->check(CLI::Range(1.0, 600.0))
      ->capture_default_str();
  cmd->add_option("--frame-kb", flags->frame_kb, "JPEG frame size aimed at, kB")->check(CLI::Range(2.0, 500.0))
      ->capture_default_str();
  cmd->add_option("--jpeg-quality", flags->jpeg_quality, "JPEG quality")->check(CLI::Range(1, 100))
      ->capture_default_str();
  cmd->add_option("--video-hz", flags->video_hz, "frame rate, Hz")->check(CLI::Range(0.1, 200.0))->capture_default_str();
  cmd->add_option("--command-hz", flags->command_hz, "trajectory rate, Hz")->check(CLI::Range(0.1, 200.0))
      ->capture_default_str();
  cmd->add_option("--state-hz", flags->state_hz, "state rate, Hz")->check(CLI::Range(0.1, 1000.0))
      ->capture_default_str();
  cmd->add_option("--status-hz", flags->status_hz, "heartbeat rate, Hz")->check(CLI::Range(0.1, 100.0))
      ->capture_default_str();
  cmd->add_option("--qos", flags->qos_file, "Fast DDS XML profiles (default config/qos/profiles.xml)");
  cmd->add_option("--participant-profile", flags->participant_profile, "participant profile of both ends")
      ->capture_default_str();
  cmd->add_option("--domain", flags->domain_id, "DDS domain id (-1: 1 + pid % 229)")->check(CLI::Range(-1, 230))
      ->capture_default_str();
  cmd->add_flag("--json", flags->json, "machine-readable output");
  cmd->final_callback([flags] {
    try {
      flags->link.validate();
    } catch (const std::invalid_argument& e) {
      std::cerr << "bench link: " << e.what() << std::endl;
      throw CLI::RuntimeError(2);
    }
    throw CLI::RuntimeError(run_link_bench(*flags));
  });
}

}  // namespace mav::tools
