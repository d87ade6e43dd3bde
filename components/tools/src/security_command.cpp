#include "security_command.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <condition_variable>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>

#include "bench_messages.hpp"
#include "mav_planningPubSubTypes.h"
#include "mav_runtime/pubsub.hpp"
#include "mav_security/access_table.hpp"
#include "mav_security/check.hpp"
#include "mav_security/documents.hpp"
#include "mav_security/init.hpp"
#include "mav_security/layout.hpp"
#include "mav_statePubSubTypes.h"
#include "sensor_msgsPubSubTypes.h"

namespace mav::tools {

namespace fs = std::filesystem;

namespace {

// ---- mav security init / check -------------------------------------------------------------

struct InitFlags {
  security::SecurityInitOptions options;
};

std::string utc_date(std::int64_t unix_s) { return security::format_utc(unix_s, "%Y-%m-%d %H:%M UTC"); }

int run_init(const InitFlags& flags) {
  const security::SecurityInitResult r = security::init_security(flags.options);
  for (const auto& f : r.files) std::printf("wrote %s\n", f.c_str());
  std::string hosts;
  for (const auto& h : flags.options.hosts) hosts += (hosts.empty() ? "" : ", ") + h;
  std::printf("DDS Security set for %s in %s: valid %s to %s, domains %d-%d, rtps protection %s, simulation topics %s, flight metadata %s.\n"
              "Each host needs the shared files and its own folder (never another host's key.pem); "
              "start components with --security DIR --host HOST, or put `security: DIR` in the deploy file.\n",
              hosts.c_str(), flags.options.out_dir.c_str(), utc_date(r.not_before_unix_s).c_str(),
              utc_date(r.not_after_unix_s).c_str(), flags.options.domain_min, flags.options.domain_max,
              flags.options.rtps_protection.c_str(), flags.options.simulation_topics.c_str(),
              flags.options.flight_metadata.c_str());
  return 0;
}

struct CheckFlags {
  std::string dir;
  std::vector<std::string> hosts;  // empty: every host folder the directory has
};

int run_check(const CheckFlags& flags) {
  std::vector<std::string> hosts = flags.hosts;
  if (hosts.empty()) {
    for (const auto& row : security::host_access_table()) {
      if (fs::is_directory(fs::path(flags.dir) / row.host)) hosts.emplace_back(row.host);
    }
    if (hosts.empty()) {
      std::cerr << flags.dir << ": no host folder (" << security::known_host_names() << ")" << std::endl;
      return 1;
    }
  }
  int failed = 0;
  for (const auto& host : hosts) {
    if (const auto problem = security::check_security_dir(flags.dir, host)) {
      std::cerr << "FAIL " << host << ": " << *problem << std::endl;
      ++failed;
    } else {
      const security::HostAccess* row = security::find_host_access(host);
      std::printf("ok   %s: identity, permissions and governance verify", host.c_str());
      if (row != nullptr) std::printf(" (may publish %zu, subscribe %zu topic patterns)", row->publish.size(), row->subscribe.size());
      std::printf("\n");
    }
  }
  return failed == 0 ? 0 : 1;
}

// ---- the secured latency benchmark ---------------------------------------------------------

using Clock = std::chrono::steady_clock;
constexpr auto kArrivalTimeout = std::chrono::seconds(2);
constexpr auto kMatchTimeout = std::chrono::seconds(20);  // authentication handshakes included

double process_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

/// The sequence number the reader saw last and when, for the writer to wait on.
class Arrivals {
 public:
  void put(std::uint32_t seq) {
    const auto now = Clock::now();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      seq_ = seq;
      at_ = now;
    }
    cv_.notify_all();
  }
  std::optional<Clock::time_point> wait_for(std::uint32_t seq) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!cv_.wait_for(lock, kArrivalTimeout, [&] { return seq_ == seq; })) return std::nullopt;
    return at_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::uint32_t seq_ = 0xFFFFFFFF;
  Clock::time_point at_;
};

struct RunSamples {
  std::vector<double> latency_us;
  std::size_t lost = 0;
  double cpu_us = 0;
};

/// A vehicle-side and a base-station-side participant, plain or with the set's identities.
struct BenchPair {
  BenchPair(const SecurityBenchOptions& o, runtime::Transport transport, bool secured) {
    runtime::ParticipantOptions po;
    // The secured pair on a domain of its own: the plain pair's discovery must not make it try
    // (and fail) to authenticate strangers during the measurement, nor the reverse.
    po.domain_id = secured ? (o.domain_id < 230 ? o.domain_id + 1 : o.domain_id - 1) : o.domain_id;
    po.transport = transport;
    po.qos_file = o.qos_file;
    po.security_dir = secured ? o.security_dir : "";
    po.name = secured ? "bench_vehicle_secured" : "bench_vehicle";
    po.host = "vehicle";
    vehicle = std::make_unique<runtime::Participant>(po, log, counters_vehicle);
    po.name = secured ? "bench_base_station_secured" : "bench_base_station";
    po.host = "base_station";
    base_station = std::make_unique<runtime::Participant>(po, log, counters_base);
  }
  runtime::Logger log{runtime::LogLevel::kWarn};
  runtime::Counters counters_vehicle, counters_base;
  std::unique_ptr<runtime::Participant> vehicle, base_station;
};

using runtime::bench::get_seq;
using runtime::bench::make_message;
using runtime::bench::set_seq;

/// One run: `samples` messages, each written after the previous one arrived.
template <class PubSubT>
RunSamples run_once(const SecurityBenchOptions& o, runtime::Participant& writer, runtime::Participant& reader,
                    const std::string& topic, const std::string& profile) {
  using M = typename PubSubT::type;
  Arrivals arrivals;
  auto sub = runtime::make_subscriber<PubSubT>(reader, topic, profile,
                                               [&](const M& m, const runtime::ReceiveInfo&) { arrivals.put(get_seq(m)); });
  auto pub = runtime::make_publisher<PubSubT>(writer, topic, profile);
  pub.wait_for_subscribers(1, kMatchTimeout);
  sub.wait_for_publishers(1, kMatchTimeout);
  M message = make_message(static_cast<M*>(nullptr));
  RunSamples out;
  double cpu_start = 0;
  for (std::uint32_t i = 0; i < o.warmup + o.samples; ++i) {
    if (i == o.warmup) cpu_start = process_cpu_us();
    set_seq(message, i);
    const auto t0 = Clock::now();
    pub.publish(message);
    const auto at = arrivals.wait_for(i);
    if (!at) {
      ++out.lost;
      continue;
    }
    if (i >= o.warmup) out.latency_us.push_back(std::chrono::duration<double, std::micro>(*at - t0).count());
  }
  out.cpu_us = process_cpu_us() - cpu_start;
  sub.reset();
  return out;
}

SecurityBenchRow::Side summarise(RunSamples s, std::size_t messages) {
  SecurityBenchRow::Side side;
  side.samples = s.latency_us.size();
  side.lost = s.lost;
  side.cpu_us_per_message = messages > 0 ? s.cpu_us / static_cast<double>(messages) : 0.0;
  if (s.latency_us.empty()) return side;
  std::sort(s.latency_us.begin(), s.latency_us.end());
  auto pct = [&](double p) {
    return s.latency_us[std::min(s.latency_us.size() - 1, static_cast<std::size_t>(p * s.latency_us.size()))];
  };
  side.p50_us = pct(0.50);
  side.p95_us = pct(0.95);
  side.p99_us = pct(0.99);
  return side;
}

/// One message kind: plain and secured runs alternate (order swapped each round) so a busy
/// moment of the machine lands on both; each side's samples are pooled over the rounds.
template <class PubSubT>
SecurityBenchRow run_case(const SecurityBenchOptions& o, runtime::Transport transport, BenchPair& plain,
                          BenchPair& secured, const std::string& name, std::size_t bytes, bool from_vehicle,
                          const std::string& suffix, const std::string& profile) {
  RunSamples pooled[2];
  for (std::size_t round = 0; round < o.rounds; ++round) {
    std::cerr << "bench dds --security: " << name << " over " << runtime::to_string(transport) << ", round "
              << round + 1 << "/" << o.rounds << std::endl;
    for (int k = 0; k < 2; ++k) {
      const bool secure = (k == 0) == (round % 2 == 0);
      BenchPair& pair = secure ? secured : plain;
      runtime::Participant& writer = from_vehicle ? *pair.vehicle : *pair.base_station;
      runtime::Participant& reader = from_vehicle ? *pair.base_station : *pair.vehicle;
      // A fresh namespace per run (the permissions' '*'), so no endpoint of an earlier run matches.
      const std::string topic = "rt/bench" + std::to_string(round) + (secure ? "s" : "p") + "/" + suffix;
      RunSamples s = run_once<PubSubT>(o, writer, reader, topic, profile);
      RunSamples& pool = pooled[secure ? 1 : 0];
      pool.latency_us.insert(pool.latency_us.end(), s.latency_us.begin(), s.latency_us.end());
      pool.lost += s.lost;
      pool.cpu_us += s.cpu_us;
    }
  }
  SecurityBenchRow row;
  row.message = name;
  row.direction = from_vehicle ? "vehicle->base_station" : "base_station->vehicle";
  row.transport = std::string(runtime::to_string(transport));
  row.protection = std::string(security::to_string(security::protection_for("rt/mav1/" + suffix).data));
  row.payload_bytes = bytes;
  row.plain = summarise(std::move(pooled[0]), o.samples * o.rounds);
  row.secured = summarise(std::move(pooled[1]), o.samples * o.rounds);
  return row;
}

}  // namespace

std::vector<SecurityBenchRow> run_security_bench(const SecurityBenchOptions& o) {
  for (const char* host : {"vehicle", "base_station"}) {
    if (const auto problem = security::check_security_dir(o.security_dir, host)) {
      throw std::runtime_error("bench dds --security needs the vehicle and base_station identities: " + *problem);
    }
  }
  runtime::disable_intraprocess_delivery();
  std::vector<SecurityBenchRow> rows;
  for (const auto& t : o.transports) {
    const runtime::Transport transport = runtime::parse_transport(t);
    BenchPair plain(o, transport, false);
    BenchPair secured(o, transport, true);
    rows.push_back(run_case<sensor_msgs::msg::ImagePubSubType>(o, transport, plain, secured, "image_640x480_mono8",
                                                               640 * 480, true, "camera/front/image_raw", "state"));
    rows.push_back(run_case<msg::VehicleStatePubSubType>(o, transport, plain, secured, "vehicle_state",
                                                         sizeof(double) * 61, true, "state", "state"));
    rows.push_back(run_case<msg::TrajectoryPubSubType>(o, transport, plain, secured, "trajectory",
                                                       30 * 8 * sizeof(double), false, "plan/trajectory", "command"));
  }
  return rows;
}

void register_security_command(CLI::App& app) {
  CLI::App* sec = app.add_subcommand("security", "DDS Security credentials: make a set, check a host's");
  sec->require_subcommand(1);

  auto init = std::make_shared<InitFlags>();
  CLI::App* i = sec->add_subcommand(
      "init", "identity and permissions CAs, a certificate and key per host, the signed governance and permissions");
  i->add_option("--out", init->options.out_dir, "directory to write the set to")->required();
  i->add_option("--hosts", init->options.hosts, "hosts to make identities for (" + security::known_host_names() + ")")
      ->delimiter(',')
      ->capture_default_str();
  i->add_option("--days", init->options.validity_days, "validity of certificates and grants, days")
      ->capture_default_str();
  i->add_option("--domain-min", init->options.domain_min, "lowest DDS domain id covered")->capture_default_str();
  i->add_option("--domain-max", init->options.domain_max, "highest DDS domain id covered")->capture_default_str();
  i->add_option("--rtps-protection", init->options.rtps_protection, "whole-message protection: NONE|SIGN|ENCRYPT")
      ->capture_default_str();
  i->add_option("--simulation-topics", init->options.simulation_topics,
                "per-message protection of the simulator's streams (rt/clock, rt/*/sim/*): NONE|SIGN|ENCRYPT")
      ->capture_default_str();
  i->add_option("--flight-metadata", init->options.flight_metadata,
                "submessage protection of the flight streams (their payload is always encrypted): ENCRYPT|SIGN")
      ->capture_default_str();
  i->add_flag("--force", init->options.overwrite, "replace the files of an existing set");
  i->final_callback([init] { throw CLI::RuntimeError(run_init(*init)); });

  auto check = std::make_shared<CheckFlags>();
  CLI::App* c = sec->add_subcommand("check", "whether a host can start with a security directory (as components check)");
  c->add_option("dir", check->dir, "the security directory")->required();
  c->add_option("--host", check->hosts, "host(s) to check (default: every host folder in DIR)")->delimiter(',');
  c->final_callback([check] { throw CLI::RuntimeError(run_check(*check)); });
}

}  // namespace mav::tools
