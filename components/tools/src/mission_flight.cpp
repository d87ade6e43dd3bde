// `mav fly --mission FILE`: the whole system flying a mission (seed Sec. VI-C). Writes the
// flight's configs and deploy file into the output folder, starts every host through the
// launcher's supervisor, watches the flight over DDS (flight_watch.cpp), shows progress, stops
// after the requested distance (or the time limit, or when a component gives up), and writes
// summary.json, topdown.png, the example frames and report.html (flight_report.cpp).
#include "mission_flight.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <thread>
#include <unistd.h>

#include "fault_injector.hpp"
#include "fault_watch.hpp"
#include "flight_report.hpp"
#include "flight_watch.hpp"
#include "mav_evaluation/charts.hpp"
#include "mav_files/atomic_file.hpp"
#include "mav_launch/deploy_file.hpp"
#include "mav_launch/launch_plan.hpp"
#include "mav_launch/supervisor.hpp"
#include "mav_runtime/paths.hpp"
#include "mav_world/forest.hpp"
#include "mav_world/forest_options.hpp"
#include "mav_world/top_down.hpp"
#include "mission_files.hpp"
#include "mission_spec.hpp"
#include "tool_participant.hpp"

namespace mav::tools {

namespace {

struct MissionFlightFlags {
  MissionFlightRequest request;
  bool json = false;
  bool realtime = true;
  std::vector<std::string> faults;  ///< --fault specs, parsed in the callback
};

/// The forest from above, cropped to the flown area with a margin (a 400 m forest at 4 px/m
/// is wider than any screen; the flight is what matters).
void write_top_down(const std::string& world_file, const FlightWatch::Result& r, const std::string& path) {
  const world::Forest forest =
      world::generate_forest(world::ForestOptions::from_config(config::Node::load_file(world_file)));
  std::vector<world::TopDownMark> marks;
  for (const auto& c : r.contacts) marks.push_back({c.xy, cv::Scalar(0, 0, 255), 6, ""});
  for (const auto& e : r.interventions) marks.push_back({e.xy, cv::Scalar(0, 160, 255), 5, ""});
  constexpr double kPxPerM = 4.0, kMarginM = 15.0;
  const cv::Mat full = world::render_top_down(forest, kPxPerM, r.path, marks);
  if (r.path.empty()) {
    world::write_png(path, full);
    return;
  }
  Eigen::Vector2d lo = r.path.front(), hi = r.path.front();
  for (const auto& p : r.path) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const world::ForestOptions& o = forest.options();
  const auto col = [&](double x) { return static_cast<int>(std::floor((x - o.x_min_m) * kPxPerM)); };
  const auto row = [&](double y) { return static_cast<int>(std::floor((o.y_max_m - y) * kPxPerM)); };
  cv::Rect crop(cv::Point(col(lo.x() - kMarginM), row(hi.y() + kMarginM)),
                cv::Point(col(hi.x() + kMarginM), row(lo.y() - kMarginM)));
  crop &= cv::Rect(0, 0, full.cols, full.rows);
  world::write_png(path, crop.area() > 0 ? full(crop).clone() : full);
}

nlohmann::ordered_json pipeline_json(const FlightWatch::Result& r) {
  const auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::ordered_json stages = nlohmann::json::array();
  for (const evaluation::StageFigures& s : r.pipeline.stages) {
    stages.push_back({{"name", s.name},
                      {"frames", s.frames},
                      {"reached_fraction", s.reached_fraction},
                      {"rate_hz", s.rate_hz},
                      {"p50_ms", num(s.p50_ms)},
                      {"p95_ms", num(s.p95_ms)},
                      {"p99_ms", num(s.p99_ms)},
                      {"max_ms", num(s.max_ms)},
                      {"step_p50_ms", num(s.step_p50_ms)},
                      {"step_p95_ms", num(s.step_p95_ms)}});
  }
  return {{"realtime_factor", r.realtime_factor},
          {"camera_frames", r.pipeline.camera_frames},
          {"vo_dropped_fraction", r.pipeline.vo_dropped_fraction},
          {"stages", stages}};
}

/// The viewer's URLs once it listens (it writes the file then): true when printed.
bool print_viewer_urls(const std::string& file) {
  std::ifstream in(file);
  if (!in) return false;
  std::string kind, url;
  while (in >> kind >> url) {
    if (kind == "page") std::cerr << "live view: open " << url << " in a browser\n";
    else if (kind == "foxglove") std::cerr << "live view: Foxglove connects to " << url << "\n";
  }
  return true;
}

}  // namespace

MissionFlightOutcome fly_mission(const MissionFlightRequest& req) {
  const std::string src = runtime::source_dir();
  MissionSpec m = MissionSpec::load(req.mission, src);
  if (req.seed) m.seed = req.seed;
  if (!req.mode.empty()) m.mode = req.mode;
  if (req.speed_mps) m.override_speed(*req.speed_mps, req.speed_source, req.speed_key);
  if (req.distance_m) m.distance_m = *req.distance_m;
  const int domain = req.domain >= 0 ? req.domain : 1 + static_cast<int>(::getpid() % 229);
  MissionFlightOutcome outcome;
  outcome.out_dir = req.out.empty() ? "/tmp/mav_flight_" + std::to_string(::getpid()) : req.out;
  const std::string& out = outcome.out_dir;
  if (!req.security_dir.empty() && (req.record || req.view)) {
    // Both run as components of a flight host, whose signed permissions cover that host's own
    // streams only; the observer identity that may read everything is the watch's.
    throw std::invalid_argument(std::string("--security with ") + (req.record ? "--record" : "--view") +
                                ": the recorder and the viewer would run under a host's permissions, which do not "
                                "grant them every topic; record with `mav record --security DIR` (the observer) instead");
  }
  const FlightFiles files =
      write_flight_files(m, src, out, domain, {req.transport, req.qos_file, req.link, req.lockstep, req.security_dir},
                         {req.record, req.view});

  const launch::DeployPaths paths{src, runtime::executable_dir()};
  const launch::DeployFile deploy = launch::load_deploy_file(files.deploy, paths);
  std::vector<launch::ProcessSpec> processes = launch::plan_launch(deploy, {}, {});
  if (!req.faults.empty() && req.lockstep) {
    throw std::invalid_argument(
        "faults need a realtime flight: in lockstep the simulator waits for every component at every step, "
        "so it would wait for a killed one for ever (and lockstep components are never restarted)");
  }
  FaultInjector faults(req.faults, processes);
  std::vector<std::string> process_names;  // the heartbeats the watch takes
  for (const launch::ProcessSpec& p : processes) process_names.push_back(p.name);
  if (req.dry_run) {
    for (const launch::ProcessSpec& p : processes) {
      std::string line;
      for (const std::string& a : p.argv) line += (line.empty() ? "" : " ") + a;
      std::cout << line << "\n";
    }
    std::cerr << "dry run: the flight's files are in " << out << " (mav launch " << files.deploy << " flies it)\n";
    outcome.summary = {{"dry_run", true}, {"deploy", files.deploy}};
    return outcome;
  }
  launch::SupervisorOptions so;
  so.handle_signals = req.handle_signals;
  // A backstop: the harness stops it earlier. Lockstep runs as fast as the slowest component.
  so.duration_s = req.lockstep ? 20.0 * m.effective_time_limit_s() + 120.0 : m.effective_time_limit_s() + 60.0;
  auto log = std::make_shared<std::ofstream>(out + "/flight.log");
  auto log_mutex = std::make_shared<std::mutex>();
  launch::Supervisor supervisor(std::move(processes), so, [log, log_mutex](std::string_view line) {
    std::lock_guard<std::mutex> lock(*log_mutex);
    *log << line << '\n' << std::flush;  // complete up to the last line, however the harness ends
  });

  DdsFlags dds;
  dds.domain_id = domain;
  if (!req.transport.empty()) dds.transport = req.transport;  // the harness talks the flight's way
  if (!req.link.empty()) dds.transport = "lossy-udp";          // (from no host: never emulated itself)
  dds.qos_file = req.qos_file;
  // The injected garbage comes from a participant without credentials: on a secured flight it
  // must reach no one (issue 9), so only the watch gets the observer identity.
  DdsFlags watch_dds = dds;
  watch_dds.security_dir = req.security_dir;
  ToolParticipant tool(watch_dds, "fly mission");
  FlightWatch watch(*tool.participant, deploy.vehicle, {}, process_names);
  // Its own participant: what it sends reaches the harness's watch like any other reader.
  std::unique_ptr<ToolParticipant> garbage_participant;
  std::unique_ptr<GarbageInjector> garbage;
  if (req.garbage) {
    garbage_participant = std::make_unique<ToolParticipant>(dds, "fly garbage");
    garbage = std::make_unique<GarbageInjector>(*garbage_participant->participant, deploy.vehicle, *req.garbage);
  }
  std::unique_ptr<FaultWatch> fault_watch;
  if (!faults.empty()) fault_watch = std::make_unique<FaultWatch>(*tool.participant, deploy.vehicle);

  std::cerr << "mission " << m.file << ": mode " << m.mode << ", " << m.distance_m << " m at " << m.speed_mps
            << " m/s toward (" << m.goal_w_m.x() << ", " << m.goal_w_m.y() << "), seed "
            << (m.seed ? std::to_string(*m.seed) : std::string("of the world file")) << ", domain " << domain
            << (req.lockstep ? ", lockstep" : ", realtime") << "; files and log in " << out << "\n";
  std::atomic<bool> supervisor_done{false};
  int supervisor_rc = 0;
  std::thread runner([&] {
    supervisor_rc = supervisor.run();
    supervisor_done = true;
  });
  const auto wall_start = std::chrono::steady_clock::now();
  std::string end_reason;
  double last_print_s = -1e9;
  double last_sim_s = -1.0, last_advance_wall_s = 0.0;
  bool viewer_url_printed = false;
  while (true) {
    // Faults are sent on time to within this poll (a stall's SIGCONT too).
    std::this_thread::sleep_for(std::chrono::milliseconds(faults.empty() ? 200 : 20));
    if (supervisor_done) {
      end_reason = "the system stopped before the end of the mission (see " + out + "/flight.log)";
      break;
    }
    if (req.view && !viewer_url_printed) viewer_url_printed = print_viewer_urls(out + "/viewer_urls.txt");
    const FlightProgress p = watch.progress();
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    if (req.progress && wall_s - last_print_s >= 5.0) {
      last_print_s = wall_s;
      std::fprintf(stderr, "  t %6.1f s (sim %6.1f s): %7.1f of %.0f m flown autonomously, %zu interventions, %zu contacts\n",
                   wall_s, p.sim_s, p.autonomous_m, m.distance_m, p.interventions, p.contacts);
    }
    if (fault_watch && p.have_truth) faults.poll(p.sim_s, fault_watch->sim_now_ns(), supervisor);
    if (garbage && !garbage->started() && p.have_truth && p.sim_s >= req.garbage->start_sim_s) {
      garbage->start();
      std::cerr << "garbage: " << req.garbage->rate_hz << " bad samples per second onto every topic from t = "
                << p.sim_s << " s\n";
    }
    if (req.end_after_faults && faults.finished(p.sim_s, req.fault_settle_s)) {
      end_reason = "fault schedule done";
      break;
    }
    if (p.autonomous_m >= m.distance_m && !req.end_after_faults) {
      end_reason = "distance reached";
      break;
    }
    if (p.sim_s >= m.effective_time_limit_s()) {
      end_reason = "time limit reached";
      break;
    }
    if (!p.have_truth && wall_s > 60.0) {
      end_reason = "no ground truth from the simulator within 60 s";
      break;
    }
    if (p.sim_s > last_sim_s) {
      last_sim_s = p.sim_s;
      last_advance_wall_s = wall_s;
    } else if (p.have_truth && wall_s - last_advance_wall_s > 60.0) {
      // A lockstep simulator waits for a component that will not finish its tick (its heartbeat
      // names it: the monitor's and flight.log's "lockstep: waiting for").
      end_reason = "the simulation stopped advancing for 60 s (see " + out + "/flight.log)";
      break;
    }
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  FlightWatch::Result r = watch.finish();
  std::vector<evaluation::FaultOutcome> fault_outcomes;
  if (fault_watch) {
    fault_outcomes = faults.outcomes(fault_watch->timeline());
    fault_watch.reset();
  }
  if (garbage) garbage->stop();
  supervisor.request_stop();
  runner.join();
  bool all_clean = true;
  for (const launch::ProcessResult& pr : supervisor.results()) all_clean = all_clean && pr.clean && !pr.gave_up;

  const FlightProgress& p = r.progress;
  const double per_contact = r.contacts.empty() ? p.distance_m : p.distance_m / r.contacts.size();
  // The paper's figure: autonomous distance per intervention (with none, the whole distance is a
  // lower bound of it).
  const double per_intervention = r.interventions.empty() ? p.autonomous_m : p.autonomous_m / r.interventions.size();
  nlohmann::ordered_json j{{"mission", m.file},
                           {"mode", m.mode},
                           {"seed", m.seed ? nlohmann::json(*m.seed) : nlohmann::json(nullptr)},
                           {"speed_mps", m.speed_mps},
                           {"wind", m.wind},
                           {"timing", req.lockstep ? "lockstep" : "realtime"},
                           {"recording", req.record ? nlohmann::json(out + "/flight.mcap") : nlohmann::json(nullptr)},
                           {"security", req.security_dir.empty() ? nlohmann::json(nullptr)
                                                                 : nlohmann::json(std::filesystem::absolute(req.security_dir).string())},
                           {"end", end_reason},
                           {"distance_m", p.distance_m},
                           {"autonomous_distance_m", p.autonomous_m},
                           {"autonomous_without_plan_m", p.without_plan_m},
                           {"start_xy_m", {r.first_xy.x(), r.first_xy.y()}},
                           {"end_xy_m", {r.last_xy.x(), r.last_xy.y()}},
                           {"goal_progress_m", (m.goal_w_m - r.first_xy).norm() - (m.goal_w_m - r.last_xy).norm()},
                           {"interventions", r.interventions.size()},
                           {"distance_per_intervention_m", per_intervention},
                           {"distance_per_intervention_is_lower_bound", r.interventions.empty()},
                           {"sim_time_s", p.sim_s},
                           {"wall_time_s", wall_s},
                           {"mean_speed_mps", p.sim_s > 0 ? p.distance_m / p.sim_s : 0.0},
                           {"contacts", r.contacts.size()},
                           {"distance_per_contact_m", per_contact},
                           {"all_components_clean", all_clean}};
  nlohmann::ordered_json contacts = nlohmann::json::array();
  for (const auto& c : r.contacts) {
    contacts.push_back({{"t_s", 1e-9 * static_cast<double>(c.t_ns)},
                        {"x_m", c.xy.x()},
                        {"y_m", c.xy.y()},
                        {"speed_mps", c.speed_mps},
                        {"at_distance_m", c.at_distance_m}});
  }
  j["contact_events"] = contacts;
  nlohmann::ordered_json iv = nlohmann::json::array();
  for (const auto& e : r.interventions) {
    iv.push_back({{"t_s", 1e-9 * static_cast<double>(e.t_ns)},
                  {"x_m", e.xy.x()},
                  {"y_m", e.xy.y()},
                  {"speed_mps", e.speed_mps},
                  {"reason", e.reason},
                  {"autonomous_since_previous_m", e.autonomous_since_previous_m}});
  }
  j["intervention_events"] = iv;
  nlohmann::ordered_json comps = nlohmann::json::object();
  for (const auto& [name, h] : r.health) {
    comps[name] = {{"state", h.state},
                   {"cpu_percent", h.cpu_percent},
                   {"mean_cpu_percent", h.beats ? h.cpu_sum / static_cast<double>(h.beats) : 0.0},
                   {"max_cpu_percent", h.cpu_max},
                   {"peak_rss_mb", h.peak_rss_bytes / 1e6},
                   {"counters", h.counters}};
  }
  j["components"] = comps;
  if (garbage) j["garbage"] = garbage->summary();
  j["harness_rejected_samples"] = r.rejected_samples;
  if (!req.faults.empty()) {
    nlohmann::ordered_json fj = faults_json(fault_outcomes, req.max_resume_s);
    std::size_t k = 0;
    for (const FaultInjector::Scheduled& f : faults.schedule()) {
      if (!f.sent || k >= fj.size()) continue;
      fj[k]["sent_wall_ns"] = f.sent_wall_ns;    // against a recording's log times
      fj[k]["ended_wall_ns"] = f.ended_wall_ns;
      ++k;
    }
    j["faults"] = fj;
    j["faults_max_resume_s"] = req.max_resume_s;
  }
  j["pipeline"] = pipeline_json(r);
  {
    // The estimate's drift against the truth (the frame everything onboard flies in).
    const EstimateDrift& d = r.drift;
    double max_pos = 0.0, max_yaw = 0.0;
    for (const double e : d.position_error_m) max_pos = std::max(max_pos, e);
    for (const double e : d.yaw_error_rad) max_yaw = std::max(max_yaw, std::abs(e));
    j["estimate_drift"] = {{"samples", d.t_s.size()},
                           {"max_position_error_m", max_pos},
                           {"final_position_error_m", d.position_error_m.empty() ? 0.0 : d.position_error_m.back()},
                           {"max_abs_yaw_error_deg", max_yaw * 180.0 / M_PI},
                           {"final_yaw_error_deg", d.yaw_error_rad.empty() ? 0.0 : d.yaw_error_rad.back() * 180.0 / M_PI}};
    if (d.t_s.size() >= 2) {
      evaluation::LinePlot plot;
      plot.title = "state estimate against the truth";
      plot.x_label = "simulated time, s";
      plot.y_label = "position error m / heading error deg";
      std::vector<double> yaw_deg;
      for (const double e : d.yaw_error_rad) yaw_deg.push_back(e * 180.0 / M_PI);
      plot.series = {{"position error, m", d.t_s, d.position_error_m}, {"heading error, deg", d.t_s, yaw_deg}};
      try {
        evaluation::write_png(out + "/estimate_drift.png", evaluation::draw_line_plot(plot, cv::Size(900, 380)));
      } catch (const std::exception& e) {
        std::cerr << "mav fly: " << e.what() << "\n";
      }
    }
  }
  nlohmann::ordered_json frames = nlohmann::json::array();
  std::filesystem::create_directories(out + "/frames");
  for (std::size_t i = 0; i < r.frames.size(); ++i) {
    char name[48];
    std::snprintf(name, sizeof name, "frames/frame_%02zu.png", i);
    try {
      evaluation::write_png(out + "/" + name, r.frames[i].composite_bgr);
    } catch (const std::exception& e) {
      std::cerr << "mav fly: " << e.what() << "\n";
      continue;
    }
    frames.push_back({{"file", name},
                      {"t_s", 1e-9 * static_cast<double>(r.frames[i].t_ns)},
                      {"valid_pixels", r.frames[i].valid_pixels},
                      {"median_abs_rel_error", r.frames[i].median_abs_rel_error}});
  }
  j["frames"] = frames;
  {
    files::write_file_atomically(out + "/summary.json", j.dump(2) + "\n");
  }
  {
    // The flown path for plots and for comparing flights (two lockstep flights of one seed
    // give the same file, up to where the shorter one stopped).
    std::string csv = "t_s,x_m,y_m,z_m,yaw_rad,pilot_in_control\n";
    char line[160];
    for (const auto& q : r.truth_10hz) {
      std::snprintf(line, sizeof line, "%.1f,%.6f,%.6f,%.6f,%.6f,%d\n", q.t_s, q.x_m, q.y_m, q.z_m, q.yaw_rad,
                    q.pilot ? 1 : 0);
      csv += line;
    }
    files::write_file_atomically(out + "/path.csv", csv);
  }
  try {
    write_top_down(files.world, r, out + "/topdown.png");
  } catch (const std::exception& e) {
    std::cerr << "mav fly: no top-down picture: " << e.what() << "\n";
  }
  try {
    write_flight_report(out, j);
  } catch (const std::exception& e) {
    std::cerr << "mav fly: no report: " << e.what() << "\n";
  }
  const bool ok =
      end_reason == "distance reached" || end_reason == "time limit reached" || end_reason == "fault schedule done";
  outcome.exit_code = ok && all_clean ? 0 : 1;
  outcome.summary = std::move(j);
  return outcome;
}

void print_fault_table(const nlohmann::ordered_json& faults, double max_resume_s) {
  const auto s = [](const nlohmann::json& v) { return v.is_number() ? v.get<double>() : NAN; };
  std::printf("%-30s %7s %9s %9s %13s %9s %6s\n", "fault", "at s", "rejoin s", "resume s", "down max m/s", "contacts",
              "pass");
  for (const auto& f : faults) {
    std::printf("%-30s %7.1f %9.2f %9.2f %13.2f %9zu %6s\n", f.value("fault", "").c_str(), f.value("t_s", 0.0),
                s(f["rejoin_s"]), s(f["resume_s"]), s(f["max_speed_while_down_mps"]),
                f.value("contacts", std::size_t{0}) + f.value("interventions", std::size_t{0}),
                f.value("passed", false) ? "yes" : "NO");
  }
  std::printf("(pass: resumed within %.1f s of the fault's end, no contact and no intervention until then)\n",
              max_resume_s);
}

void print_flight_summary(const nlohmann::ordered_json& j, const std::string& out) {
  const auto num = [&](const char* k) { return j.value(k, 0.0); };
  std::printf("\nflight: %s after %.1f m in %.1f s (mean %.2f m/s), mode %s\n", j.value("end", "").c_str(),
              num("distance_m"), num("sim_time_s"), num("mean_speed_mps"), j.value("mode", "").c_str());
  std::printf("autonomous: %.1f m, %zu interventions: %.1f m per intervention%s; %zu contacts\n",
              num("autonomous_distance_m"), j.value("interventions", std::size_t{0}), num("distance_per_intervention_m"),
              j.value("distance_per_intervention_is_lower_bound", false) ? " (at least)" : "",
              j.value("contacts", std::size_t{0}));
  if (num("autonomous_without_plan_m") > 0.2 * num("autonomous_distance_m") && num("autonomous_distance_m") > 1.0) {
    std::printf("warning: %.1f m of it with no plan flown (the controller's failsafe hover, drifting in the wind): "
                "the flight software did not fly that part\n",
                num("autonomous_without_plan_m"));
  }
  if (j.contains("pipeline")) {
    const auto& p = j["pipeline"];
    std::printf("pipeline: real-time factor %.3f, %zu camera frames, %.2f %% dropped by the VO\n",
                p.value("realtime_factor", 0.0), p.value("camera_frames", std::size_t{0}),
                100.0 * p.value("vo_dropped_fraction", 0.0));
    std::printf("  %-8s %7s %8s %8s %8s\n", "stage", "rate Hz", "p50 ms", "p95 ms", "p99 ms");
    for (const auto& s : p["stages"]) {
      const auto ms = [&](const char* k) { return s[k].is_number() ? s[k].get<double>() : NAN; };
      std::printf("  %-8s %7.2f %8.1f %8.1f %8.1f\n", s.value("name", "").c_str(), s.value("rate_hz", 0.0),
                  ms("p50_ms"), ms("p95_ms"), ms("p99_ms"));
    }
  }
  if (j.contains("estimate_drift")) {
    const auto& d = j["estimate_drift"];
    std::printf("state estimate vs truth: position error max %.2f m (end %.2f m), heading error max %.1f deg (end %.1f deg)\n",
                d.value("max_position_error_m", 0.0), d.value("final_position_error_m", 0.0),
                d.value("max_abs_yaw_error_deg", 0.0), d.value("final_yaw_error_deg", 0.0));
  }
  std::printf("%-16s %-9s %9s %8s %8s\n", "component", "state", "mean cpu%", "max cpu%", "peak MB");
  for (const auto& [name, c] : j["components"].items()) {
    std::printf("%-16s %-9s %9.1f %8.1f %8.1f\n", name.c_str(), c.value("state", "").c_str(),
                c.value("mean_cpu_percent", 0.0), c.value("max_cpu_percent", 0.0), c.value("peak_rss_mb", 0.0));
  }
  if (j.contains("faults")) print_fault_table(j["faults"], j.value("faults_max_resume_s", 3.0));
  std::printf("report: %s/report.html (summary.json, topdown.png, frames/, flight.log beside it)\n", out.c_str());
  if (j.contains("recording") && j["recording"].is_string()) {
    std::printf("recording: %s (mav bag info / mav replay; opens in Foxglove)\n", j["recording"].get<std::string>().c_str());
  }
}

void add_fly_mission_options(CLI::App& fly) {
  auto flags = std::make_shared<MissionFlightFlags>();
  MissionFlightRequest& r = flags->request;
  fly.add_option("--mission", r.mission, "mission file (config/missions/*.yaml): fly the whole system")
      ->check(CLI::ExistingFile);
  fly.add_option("--seed", r.seed, "forest and wind seed (instead of the mission's)");
  fly.add_option("--mode", r.mode, "Fig. 9 mode")->check(CLI::IsMember({"multi", "single", "reactive", "oracle"}));
  fly.add_option("--speed", r.speed_mps, "commanded speed, m/s (at most the planner library's design speed)")
      ->check(CLI::Range(0.2, 3.0));
  fly.add_option("--distance", r.distance_m, "stop after this distance, m")->check(CLI::Range(1.0, 1e6));
  auto* realtime = fly.add_flag("--realtime", flags->realtime, "simulator paced by the wall clock (the default)");
  fly.add_flag("--lockstep", r.lockstep,
               "simulator waits for every component at every step: the same seed gives the same flight on any "
               "machine (latencies in simulated time)")
      ->excludes(realtime);
  fly.add_option("--out", r.out, "output folder (default /tmp/mav_flight_<pid>)");
  fly.add_option("--domain", r.domain, "DDS domain (default: derived from the process id)")->check(CLI::Range(0, 230));
  fly.add_option("--transport", r.transport, "every host's transport (default: the deploy file's, shm)")
      ->check(CLI::IsMember(runtime::transport_names()));
  fly.add_option("--link", r.link,
                 "emulated radio link between vehicle and base station, e.g. loss=10,delay_ms=20,jitter_ms=5,"
                 "rate_mbps=10,burst=3 (every host on lossy-udp)");
  fly.add_option("--qos", r.qos_file, "Fast DDS XML profiles (default config/qos/profiles.xml)")
      ->check(CLI::ExistingFile);
  fly.add_option("--security", r.security_dir,
                 "DDS Security directory (mav security init --out DIR): every host authenticates, signs and "
                 "encrypts; the flight is watched with the directory's observer identity")
      ->check(CLI::ExistingDirectory);
  fly.add_option_function<std::string>(
         "--garbage",
         [flags](const std::string& spec) {
           try {
             flags->request.garbage = parse_garbage_spec(spec);
           } catch (const std::invalid_argument& e) {
             throw CLI::ValidationError("--garbage", e.what());
           }
         },
         "publish bad samples onto every topic from START_S (default 5) simulated seconds on: RATE_HZ[@START_S] per "
         "topic, raw garbage and type-correct absurd samples (NaN, huge, wrong sizes, far stamps) in turn")
      ->type_name("RATE_HZ[@START_S]");
  fly.add_flag("--view", r.view,
               "start the live viewer on the base station (free ports) and print its page's URL and the "
               "Foxglove WebSocket's");
  fly.add_flag("--record", r.record,
               "record every topic into <out>/flight.mcap (MCAP: Foxglove, ros2 bag; mav replay, mav bag info)")
      ->excludes(fly.get_option("--link"));
  fly.add_option("--fault", flags->faults,
                 "inject a fault: kill:<process>@<t_s>, stall[=S]:<process>@<t_s> (SIGSTOP, SIGCONT S s later, "
                 "default 2), kill:host=<host>@<t_s>; t_s in simulated seconds; repeatable; realtime only "
                 "(mav eval faults runs the whole campaign)")
      ->excludes("--lockstep");
  fly.add_flag("--json", flags->json, "machine-readable summary on stdout");
  fly.add_flag("--dry-run", r.dry_run, "write the flight's files and print its command lines, fly nothing");
  fly.callback([flags, &fly] {
    if (fly.get_subcommands().empty() && flags->request.mission.empty()) throw CLI::CallForHelp();
    if (flags->request.mission.empty()) return;
    flags->request.faults.clear();
    for (const std::string& f : flags->faults) {
      try {
        flags->request.faults.push_back(evaluation::parse_fault(f));
      } catch (const std::invalid_argument& e) {
        throw CLI::ValidationError("--fault", e.what());
      }
    }
    const MissionFlightOutcome o = fly_mission(flags->request);
    if (flags->request.dry_run) return;
    if (flags->json) {
      std::cout << o.summary.dump(2) << std::endl;
    } else {
      print_flight_summary(o.summary, o.out_dir);
    }
    if (o.exit_code != 0) throw CLI::RuntimeError(o.exit_code);
  });
}

}  // namespace mav::tools
