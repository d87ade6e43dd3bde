// `mav fly --mission FILE`: the whole system flying a mission (seed Sec. VI-C). Writes the
// flight's configs and deploy file into the output folder, starts every host through the
// launcher's supervisor, watches the simulator's truth and contacts and every heartbeat over
// DDS, shows progress, stops after the requested distance (or the time limit, or when a
// component gives up), and writes summary.json and a top-down picture of the flight.
#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>
#include <unistd.h>

#include "controller_commands.hpp"
#include "mav_launch/deploy_file.hpp"
#include "mav_launch/launch_plan.hpp"
#include "mav_launch/supervisor.hpp"
#include "mav_runtime/paths.hpp"
#include "mav_runtime/pubsub.hpp"
#include "mav_runtime/topics.hpp"
#include "mav_simPubSubTypes.h"
#include "mav_systemPubSubTypes.h"
#include "mav_world/forest.hpp"
#include "mav_world/forest_options.hpp"
#include "mav_world/top_down.hpp"
#include "mission_files.hpp"
#include "mission_spec.hpp"
#include "tool_participant.hpp"

namespace mav::tools {

namespace {

struct MissionFlightFlags {
  std::string mission;
  std::optional<int> seed;
  std::string mode;
  std::optional<double> speed_mps, distance_m;
  std::string out;
  bool json = false;
  bool lockstep = false;
  bool realtime = true;
  int domain = -1;  // -1: one derived from the process id
};

struct ComponentHealth {
  std::string state;
  float cpu_percent = 0.0f;
  std::uint64_t rss_bytes = 0, peak_rss_bytes = 0;
  std::string detail;
};

/// What the harness sees of the flight, filled by DDS callbacks.
struct FlightWatch {
  std::mutex mutex;
  std::int64_t t_ns = -1, start_t_ns = -1;
  Eigen::Vector2d last_xy = Eigen::Vector2d::Zero(), first_xy = Eigen::Vector2d::Zero();
  bool have_pos = false;
  double distance_m = 0.0;             // horizontal, all of it
  double autonomous_m = 0.0;           // while the flight software was in control
  std::vector<Eigen::Vector2d> path;  // every 0.25 m
  struct Intervention {
    std::int64_t t_ns;
    Eigen::Vector2d xy;
    double speed_mps;
    std::string reason;
    double autonomous_since_previous_m;
  };
  std::vector<Intervention> interventions;
  struct Contact {
    std::int64_t t_ns;
    Eigen::Vector2d xy;
    double speed_mps;
    double at_distance_m;
  };
  std::vector<Contact> contacts;
  std::map<std::string, ComponentHealth> health;
};

const char* state_name(msg::ComponentState s) {
  switch (s) {
    case msg::COMPONENT_STARTING: return "starting";
    case msg::COMPONENT_RUNNING: return "running";
    case msg::COMPONENT_DEGRADED: return "DEGRADED";
    case msg::COMPONENT_STOPPING: return "stopping";
  }
  return "?";
}

int run_mission_flight(const MissionFlightFlags& flags) {
  if (flags.lockstep) {
    std::cerr << "mav fly: --lockstep is not available yet: the flight software is not in the simulator's lockstep "
                 "loop (docs/architecture.md, 'Simulated time and lockstep'); fly --realtime\n";
    return 2;
  }
  const std::string src = runtime::source_dir();
  MissionSpec m = MissionSpec::load(flags.mission, src);
  if (flags.seed) m.seed = flags.seed;
  if (!flags.mode.empty()) m.mode = flags.mode;
  if (flags.speed_mps) m.speed_mps = *flags.speed_mps;
  if (flags.distance_m) m.distance_m = *flags.distance_m;
  const int domain = flags.domain >= 0 ? flags.domain : 1 + static_cast<int>(::getpid() % 229);
  const std::string out = flags.out.empty() ? "/tmp/mav_flight_" + std::to_string(::getpid()) : flags.out;
  const FlightFiles files = write_flight_files(m, src, out, domain);

  const launch::DeployPaths paths{src, runtime::executable_dir()};
  const launch::DeployFile deploy = launch::load_deploy_file(files.deploy, paths);
  std::vector<launch::ProcessSpec> processes = launch::plan_launch(deploy, {}, {});
  launch::SupervisorOptions so;
  so.handle_signals = true;
  so.duration_s = m.effective_time_limit_s() + 60.0;  // a backstop: the harness stops it earlier
  auto log = std::make_shared<std::ofstream>(out + "/flight.log");
  auto log_mutex = std::make_shared<std::mutex>();
  launch::Supervisor supervisor(std::move(processes), so, [log, log_mutex](std::string_view line) {
    std::lock_guard<std::mutex> lock(*log_mutex);
    *log << line << '\n';
  });

  FlightWatch watch;
  DdsFlags dds;
  dds.domain_id = domain;
  ToolParticipant tool(dds, "fly mission");
  const std::string vehicle = deploy.vehicle;
  auto truth_sub = runtime::make_subscriber<msg::GroundTruthPubSubType>(
      *tool.participant, runtime::topic_name(vehicle, runtime::Stream::kGroundTruth), "truth",
      [&](const msg::GroundTruth& g, const runtime::ReceiveInfo&) {
        std::lock_guard<std::mutex> lock(watch.mutex);
        const Eigen::Vector2d xy(g.pos_w_m()[0], g.pos_w_m()[1]);
        if (watch.start_t_ns < 0) {
          watch.start_t_ns = g.header().t_ns();
          watch.first_xy = xy;
        }
        watch.t_ns = g.header().t_ns();
        if (watch.have_pos) {
          const double step = (xy - watch.last_xy).norm();
          watch.distance_m += step;
          if (!g.pilot_in_control()) watch.autonomous_m += step;
        }
        if (watch.path.empty() || (xy - watch.path.back()).norm() >= 0.25) watch.path.push_back(xy);
        watch.last_xy = xy;
        watch.have_pos = true;
      });
  auto contact_sub = runtime::make_subscriber<msg::CollisionEventPubSubType>(
      *tool.participant, runtime::topic_name(vehicle, runtime::Stream::kCollision), "event",
      [&](const msg::CollisionEvent& c, const runtime::ReceiveInfo&) {
        std::lock_guard<std::mutex> lock(watch.mutex);
        watch.contacts.push_back({c.header().t_ns(), Eigen::Vector2d(c.pos_w_m()[0], c.pos_w_m()[1]), c.speed_mps(),
                                  watch.distance_m});
      });
  auto intervention_sub = runtime::make_subscriber<msg::InterventionEventPubSubType>(
      *tool.participant, runtime::topic_name(vehicle, runtime::Stream::kIntervention), "event",
      [&](const msg::InterventionEvent& e, const runtime::ReceiveInfo&) {
        std::lock_guard<std::mutex> lock(watch.mutex);
        const char* reason = e.reason() == msg::INTERVENTION_CONTACT     ? "contact"
                             : e.reason() == msg::INTERVENTION_CLEARANCE ? "clearance"
                                                                         : "time_to_contact";
        watch.interventions.push_back({e.header().t_ns(), Eigen::Vector2d(e.pos_w_m()[0], e.pos_w_m()[1]),
                                       e.speed_mps(), reason, e.autonomous_distance_m()});
      });
  auto health_sub = runtime::make_subscriber<msg::HeartbeatPubSubType>(
      *tool.participant, runtime::topic_name(vehicle, runtime::Stream::kHeartbeat), "status",
      [&](const msg::Heartbeat& hb, const runtime::ReceiveInfo&) {
        std::lock_guard<std::mutex> lock(watch.mutex);
        ComponentHealth& h = watch.health[hb.component_name()];
        if (hb.state() == msg::COMPONENT_STOPPING) return;  // the flight's end, not its health
        h.state = state_name(hb.state());
        h.cpu_percent = hb.cpu_percent();
        h.rss_bytes = hb.rss_bytes();
        h.peak_rss_bytes = std::max(h.peak_rss_bytes, hb.rss_bytes());
        h.detail = hb.detail();
      });

  std::cerr << "mission " << m.file << ": mode " << m.mode << ", " << m.distance_m << " m at " << m.speed_mps
            << " m/s toward (" << m.goal_w_m.x() << ", " << m.goal_w_m.y() << "), seed "
            << (m.seed ? std::to_string(*m.seed) : std::string("of the world file")) << ", domain " << domain
            << "; files and log in " << out << "\n";
  std::atomic<bool> supervisor_done{false};
  int supervisor_rc = 0;
  std::thread runner([&] {
    supervisor_rc = supervisor.run();
    supervisor_done = true;
  });
  const auto wall_start = std::chrono::steady_clock::now();
  std::string end_reason;
  double last_print_s = -1e9;
  while (true) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    if (supervisor_done) {
      end_reason = "the system stopped before the end of the mission (see " + out + "/flight.log)";
      break;
    }
    double flown = 0.0, sim_s = 0.0;
    std::size_t contacts = 0, interventions = 0;
    {
      std::lock_guard<std::mutex> lock(watch.mutex);
      flown = watch.autonomous_m;
      interventions = watch.interventions.size();
      sim_s = watch.start_t_ns < 0 ? 0.0 : 1e-9 * static_cast<double>(watch.t_ns - watch.start_t_ns);
      contacts = watch.contacts.size();
    }
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    if (wall_s - last_print_s >= 5.0) {
      last_print_s = wall_s;
      std::fprintf(stderr, "  t %6.1f s (sim %6.1f s): %7.1f of %.0f m flown autonomously, %zu interventions, %zu contacts\n",
                   wall_s, sim_s, flown, m.distance_m, interventions, contacts);
    }
    if (flown >= m.distance_m) {  // autonomous distance
      end_reason = "distance reached";
      break;
    }
    if (sim_s >= m.effective_time_limit_s()) {
      end_reason = "time limit reached";
      break;
    }
    if (watch.start_t_ns < 0 && wall_s > 60.0) {
      end_reason = "no ground truth from the simulator within 60 s";
      break;
    }
  }
  supervisor.request_stop();
  runner.join();
  bool all_clean = true;
  for (const launch::ProcessResult& r : supervisor.results()) all_clean = all_clean && r.clean && !r.gave_up;

  // The summary and the picture.
  std::lock_guard<std::mutex> lock(watch.mutex);
  const double sim_s = watch.start_t_ns < 0 ? 0.0 : 1e-9 * static_cast<double>(watch.t_ns - watch.start_t_ns);
  const double per_contact = watch.contacts.empty() ? watch.distance_m : watch.distance_m / watch.contacts.size();
  // The paper's figure: autonomous distance per intervention (with none, the whole distance is a
  // lower bound of it).
  const double per_intervention =
      watch.interventions.empty() ? watch.autonomous_m : watch.autonomous_m / watch.interventions.size();
  nlohmann::ordered_json j{{"mission", m.file},
                           {"mode", m.mode},
                           {"seed", m.seed ? nlohmann::json(*m.seed) : nlohmann::json(nullptr)},
                           {"speed_mps", m.speed_mps},
                           {"end", end_reason},
                           {"distance_m", watch.distance_m},
                           {"autonomous_distance_m", watch.autonomous_m},
                           {"start_xy_m", {watch.first_xy.x(), watch.first_xy.y()}},
                           {"end_xy_m", {watch.last_xy.x(), watch.last_xy.y()}},
                           {"goal_progress_m", (m.goal_w_m - watch.first_xy).norm() - (m.goal_w_m - watch.last_xy).norm()},
                           {"interventions", watch.interventions.size()},
                           {"distance_per_intervention_m", per_intervention},
                           {"distance_per_intervention_is_lower_bound", watch.interventions.empty()},
                           {"sim_time_s", sim_s},
                           {"mean_speed_mps", sim_s > 0 ? watch.distance_m / sim_s : 0.0},
                           {"contacts", watch.contacts.size()},
                           {"distance_per_contact_m", per_contact},
                           {"all_components_clean", all_clean}};
  nlohmann::ordered_json contacts = nlohmann::json::array();
  std::vector<world::TopDownMark> marks;
  for (const auto& c : watch.contacts) {
    contacts.push_back({{"t_s", 1e-9 * static_cast<double>(c.t_ns)},
                        {"x_m", c.xy.x()},
                        {"y_m", c.xy.y()},
                        {"speed_mps", c.speed_mps},
                        {"at_distance_m", c.at_distance_m}});
    marks.push_back({c.xy, cv::Scalar(0, 0, 255), 6, ""});
  }
  j["contact_events"] = contacts;
  nlohmann::ordered_json iv = nlohmann::json::array();
  for (const auto& e : watch.interventions) {
    iv.push_back({{"t_s", 1e-9 * static_cast<double>(e.t_ns)},
                  {"x_m", e.xy.x()},
                  {"y_m", e.xy.y()},
                  {"speed_mps", e.speed_mps},
                  {"reason", e.reason},
                  {"autonomous_since_previous_m", e.autonomous_since_previous_m}});
    marks.push_back({e.xy, cv::Scalar(0, 160, 255), 5, ""});
  }
  j["intervention_events"] = iv;
  nlohmann::ordered_json comps = nlohmann::json::object();
  for (const auto& [name, h] : watch.health)
    comps[name] = {{"state", h.state}, {"cpu_percent", h.cpu_percent}, {"peak_rss_mb", h.peak_rss_bytes / 1e6}};
  j["components"] = comps;
  std::ofstream(out + "/summary.json") << j.dump(2) << "\n";
  try {
    const world::Forest forest =
        world::generate_forest(world::ForestOptions::from_config(config::Node::load_file(files.world)));
    world::write_png(out + "/topdown.png", world::render_top_down(forest, 4.0, watch.path, marks));
  } catch (const std::exception& e) {
    std::cerr << "mav fly: no top-down picture: " << e.what() << "\n";
  }
  if (flags.json) {
    std::cout << j.dump(2) << std::endl;
  } else {
    std::printf("\nflight: %s after %.1f m in %.1f s (mean %.2f m/s), mode %s\n", end_reason.c_str(), watch.distance_m,
                sim_s, sim_s > 0 ? watch.distance_m / sim_s : 0.0, m.mode.c_str());
    std::printf("autonomous: %.1f m, %zu interventions: %.1f m per intervention%s; %zu contacts\n", watch.autonomous_m,
                watch.interventions.size(), per_intervention, watch.interventions.empty() ? " (at least)" : "",
                watch.contacts.size());
    std::printf("%-16s %-9s %6s %8s\n", "component", "state", "cpu%", "peak MB");
    for (const auto& [name, h] : watch.health)
      std::printf("%-16s %-9s %6.1f %8.1f\n", name.c_str(), h.state.c_str(), h.cpu_percent, h.peak_rss_bytes / 1e6);
    std::printf("report: %s/summary.json, %s/topdown.png, log %s/flight.log\n", out.c_str(), out.c_str(), out.c_str());
  }
  const bool ok = end_reason == "distance reached" || end_reason == "time limit reached";
  return ok && all_clean ? 0 : 1;
}

}  // namespace

void add_fly_mission_options(CLI::App& fly) {
  auto flags = std::make_shared<MissionFlightFlags>();
  fly.add_option("--mission", flags->mission, "mission file (config/missions/*.yaml): fly the whole system")
      ->check(CLI::ExistingFile);
  fly.add_option("--seed", flags->seed, "forest and wind seed (instead of the mission's)");
  fly.add_option("--mode", flags->mode, "Fig. 9 mode")->check(CLI::IsMember({"multi", "single", "reactive", "oracle"}));
  fly.add_option("--speed", flags->speed_mps, "commanded speed, m/s")->check(CLI::Range(0.2, 1.5));
  fly.add_option("--distance", flags->distance_m, "stop after this distance, m")->check(CLI::Range(1.0, 1e6));
  fly.add_flag("--realtime", flags->realtime, "simulator paced by the wall clock (the default)");
  fly.add_flag("--lockstep", flags->lockstep, "simulator waits for every component (not available yet)");
  fly.add_option("--out", flags->out, "output folder (default /tmp/mav_flight_<pid>)");
  fly.add_option("--domain", flags->domain, "DDS domain (default: derived from the process id)")
      ->check(CLI::Range(0, 230));
  fly.add_flag("--json", flags->json, "machine-readable summary on stdout");
  fly.callback([flags, &fly] {
    if (fly.get_subcommands().empty() && flags->mission.empty())
      throw CLI::CallForHelp();
    if (flags->mission.empty()) return;
    const int rc = run_mission_flight(*flags);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace mav::tools
