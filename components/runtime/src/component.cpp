#include "mav_runtime/component.hpp"

#include <CLI/CLI.hpp>
#include <signal.h>

#include <atomic>
#include <cstdlib>
#include <iostream>

#include "mav_runtime/link_emulation.hpp"
#include "mav_runtime/lockstep.hpp"
#include "mav_runtime/process_stats.hpp"
#include "mav_runtime/pubsub.hpp"
#include "mav_runtime/validators.hpp"
#include "mav_security/check.hpp"
#include "mav_systemPubSubTypes.h"
#include "rosgraph_msgsPubSubTypes.h"

namespace mav::runtime {

namespace {

struct CommonFlags {
  std::string config_file;
  int domain_id = 0;
  std::string transport = "shm";
  std::string host;
  std::string link = "off";
  std::string qos_file;
  std::string participant_profile = "wired";
  std::string vehicle_id = "mav1";
  std::string instance_name;
  std::string log_level = "info";
  bool use_sim_time = false;
  bool lockstep = false;
  double heartbeat_period_s = 1.0;
  std::string security_dir;
};

/// Publishes the component's heartbeat: state, CPU, memory and every counter.
class HeartbeatPublisher {
 public:
  HeartbeatPublisher(ComponentContext& ctx)
      : ctx_(ctx),
        pub_(make_publisher<msg::HeartbeatPubSubType>(ctx.participant, ctx.topic(Stream::kHeartbeat), "status")),
        start_ns_(WallClock().now_ns()) {}

  void publish(msg::ComponentState state, const std::string& detail) {
    msg::Heartbeat hb;
    hb.vehicle_id(ctx_.vehicle_id);
    hb.component_name(ctx_.instance_name);
    hb.header().t_ns(ctx_.clock.now_ns());
    hb.header().seq(seq_++);
    hb.state(state);
    hb.detail(detail);
    hb.uptime_ms(static_cast<std::uint64_t>((WallClock().now_ns() - start_ns_) / 1'000'000));
    hb.cpu_percent(static_cast<float>(stats_.cpu_percent_since_last()));
    hb.rss_bytes(ProcessStats::rss_bytes());
    for (const auto& [name, value] : ctx_.counters.snapshot()) {
      msg::Counter c;
      c.name(name);
      c.value(value);
      hb.counters().push_back(c);
    }
    pub_.publish(hb);
  }

 private:
  ComponentContext& ctx_;
  Publisher<msg::HeartbeatPubSubType> pub_;
  std::int64_t start_ns_;
  std::uint32_t seq_ = 0;
  ProcessStats stats_;
};

int config_failure(const std::exception& e) {
  std::cerr << e.what() << std::endl;
  return 2;
}

}  // namespace

int run_component(int argc, char** argv, const ComponentSpec& spec) {
  CommonFlags flags;
  flags.instance_name = spec.name;
  if (const char* d = std::getenv("MAV_DOMAIN"); d != nullptr) flags.domain_id = std::atoi(d);

  CLI::App app(spec.summary, "mav_" + spec.name);
  app.add_option("--config", flags.config_file, "component configuration (YAML)")->check(CLI::ExistingFile);
  app.add_option("--domain", flags.domain_id, "DDS domain id (env MAV_DOMAIN)")->check(CLI::Range(0, 230))
      ->capture_default_str();
  app.add_option("--transport", flags.transport, "shm|udp|tcp|lossy-udp on 127.0.0.1, or the XML profile's")
      ->check(CLI::IsMember(transport_names()))->capture_default_str();
  app.add_option("--host", flags.host, "deploy host of this process (sim|vehicle|base_station); lossy-udp emulates "
                                       "the link between the vehicle and base-station sides");
  app.add_option("--link", flags.link, "lossy-udp link emulation: " + link_spec_help())->capture_default_str();
  app.add_option("--qos", flags.qos_file, "Fast DDS XML profiles (default config/qos/profiles.xml)");
  app.add_option("--participant-profile", flags.participant_profile, "participant profile in the QoS file")
      ->capture_default_str();
  app.add_option("--vehicle", flags.vehicle_id, "vehicle id: topic namespace and message key")->capture_default_str();
  app.add_option("--name", flags.instance_name, "instance name in logs and heartbeats")->capture_default_str();
  app.add_option("--log-level", flags.log_level, "debug|info|warn|error")
      ->check(CLI::IsMember({"debug", "info", "warn", "error"}))->capture_default_str();
  app.add_flag("--use-sim-time", flags.use_sim_time, "follow the simulator's clock on rt/clock");
  app.add_flag("--lockstep", flags.lockstep,
               spec.lockstep_coordinator
                   ? "coordinate the lockstep: every endpoint reliable, samples stamped with simulated time"
                   : "take part in the simulator's lockstep: inputs at its ticks, every tick acknowledged (implies "
                     "--use-sim-time)");
  app.add_option("--heartbeat-period", flags.heartbeat_period_s, "seconds between heartbeats")
      ->check(CLI::Range(0.05, 60.0))->capture_default_str();
  app.add_option("--security", flags.security_dir,
                 "DDS Security directory (`mav security init`): authenticate as --host, encrypt and sign as its "
                 "governance says, publish/subscribe only what the host's permissions grant")
      ->check(CLI::ExistingDirectory);
  if (spec.add_options) spec.add_options(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (!is_valid_vehicle_id(flags.vehicle_id)) {
    std::cerr << "--vehicle: expected [A-Za-z_][A-Za-z0-9_]*, got '" << flags.vehicle_id << "'" << std::endl;
    return 2;
  }

  // SIGINT/SIGTERM are blocked in every thread (Fast DDS threads inherit the mask) and taken
  // synchronously below, so shutdown runs on the main thread without a global flag.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  // SIGPIPE ignored: the launcher's end of our stdout/stderr may be gone (killed launcher, whose
  // PR_SET_PDEATHSIG SIGTERM is how we learn of it). The "stopping on SIGTERM" line must then fail
  // with EPIPE, not kill the process before stop() closes its files (a recording's summary).
  struct sigaction ignore_pipe {};
  ignore_pipe.sa_handler = SIG_IGN;
  sigemptyset(&ignore_pipe.sa_mask);
  ::sigaction(SIGPIPE, &ignore_pipe, nullptr);

  Logger log(parse_log_level(flags.log_level));
  Counters counters;
  try {
    config::Node config = flags.config_file.empty() ? config::Node() : config::Node::load_file(flags.config_file);
    ParticipantOptions popts;
    popts.domain_id = flags.domain_id;
    popts.qos_file = flags.qos_file;
    popts.participant_profile = flags.participant_profile;
    popts.transport = parse_transport(flags.transport);
    popts.host = flags.host;
    popts.link = parse_link_spec(flags.link);
    if (popts.link.enabled() && popts.transport != Transport::kLossyUdp) {
      throw std::invalid_argument("--link " + flags.link + " needs --transport lossy-udp, got --transport " +
                                  flags.transport);
    }
    popts.name = flags.vehicle_id + "/" + flags.instance_name;
    if (!flags.security_dir.empty()) {
      // Credentials that cannot work are a configuration error (exit 2, one line naming the
      // file), found before the participant is made.
      if (const auto problem = security::check_security_dir(flags.security_dir, flags.host)) {
        throw std::invalid_argument("--security " + flags.security_dir + " --host " + flags.host + ": " + *problem);
      }
      popts.security_dir = flags.security_dir;
    }
    const bool member = flags.lockstep && !spec.lockstep_coordinator;
    if (flags.lockstep) {
      popts.lockstep = member ? LockstepRole::kMember : LockstepRole::kCoordinator;
      popts.lockstep_exempt_topics = lockstep_exempt_topics(flags.vehicle_id);
    }
    if (member) flags.use_sim_time = true;
    Participant participant(popts, log, counters);

    WallClock wall_clock;
    SimClock sim_clock;
    Clock& clock = flags.use_sim_time ? static_cast<Clock&>(sim_clock) : wall_clock;
    // A member's samples belong to the tick after the one that wrote them (lockstep.hpp).
    if (member) participant.set_source_clock([&sim_clock] { return sim_clock.now_ns() + 1; });
    StampOrder clock_order(10'000'000'000LL, 20);  // outlives clock_sub, whose validator holds it
    Subscriber<rosgraph_msgs::msg::ClockPubSubType> clock_sub;
    if (flags.use_sim_time && !member) {
      clock_sub = make_subscriber<rosgraph_msgs::msg::ClockPubSubType>(
          participant, topic_name(flags.vehicle_id, Stream::kClock), "state",
          [&](const rosgraph_msgs::msg::Clock& c, const ReceiveInfo&) {
            sim_clock.set_time_ns(StampOrder::to_ns(c.clock().sec(), c.clock().nanosec()));
          },
          // One time decades ahead, taken, would stop this component's clock-driven work for
          // good (SimClock never goes back): the controller stopped stepping, the planner found
          // every state stale (mav fly --garbage). Jumps over 10 s are refused.
          [&clock_order](const rosgraph_msgs::msg::Clock& c) -> std::optional<std::string> {
            if (auto bad = check_clock(c)) return bad;
            return clock_order.check(StampOrder::to_ns(c.clock().sec(), c.clock().nanosec()));
          });
    }
    std::atomic<Component*> ticking{nullptr};
    std::unique_ptr<LockstepMember> lockstep;
    if (member) {
      lockstep = std::make_unique<LockstepMember>(
          participant, flags.vehicle_id, flags.instance_name, [&sim_clock](std::int64_t t) { sim_clock.set_time_ns(t); },
          [&ticking](std::int64_t t) {
            if (Component* c = ticking.load()) c->on_lockstep_tick(t);
          });
    }

    ComponentContext ctx{flags.instance_name, flags.vehicle_id, config, participant, clock, log, counters, flags.lockstep};
    std::unique_ptr<Component> component = spec.create(ctx);
    HeartbeatPublisher heartbeat(ctx);
    heartbeat.publish(msg::COMPONENT_STARTING, "");
    component->start();
    if (lockstep) {
      ticking = component.get();
      lockstep->start();
    }
    log.info() << spec.name << " started on domain " << flags.domain_id << " (" << flags.transport << "), vehicle "
               << flags.vehicle_id << (member ? ", lockstep member" : flags.lockstep ? ", lockstep coordinator" : "");

    const timespec wait{static_cast<time_t>(flags.heartbeat_period_s),
                        static_cast<long>((flags.heartbeat_period_s - static_cast<time_t>(flags.heartbeat_period_s)) * 1e9)};
    int signal_number = 0;
    while (true) {
      const Health health = component->health();
      heartbeat.publish(health.degraded ? msg::COMPONENT_DEGRADED : msg::COMPONENT_RUNNING, health.detail);
      if (component->finished()) {
        log.info() << spec.name << " finished";
        break;
      }
      signal_number = sigtimedwait(&stop_signals, nullptr, &wait);
      if (signal_number > 0) {
        log.info() << "stopping on " << (signal_number == SIGINT ? "SIGINT" : "SIGTERM");
        break;
      }
    }
    heartbeat.publish(msg::COMPONENT_STOPPING, "");
    if (lockstep) lockstep->stop();  // no tick (no delivery into the component) from here on
    clock.interrupt();
    component->stop();
    component.reset();
    clock_sub.reset();
    return 0;
  } catch (const config::ConfigError& e) {
    return config_failure(e);
  } catch (const std::invalid_argument& e) {
    return config_failure(e);
  } catch (const std::exception& e) {
    log.error() << spec.name << ": " << e.what();
    return 1;
  }
}

}  // namespace mav::runtime
