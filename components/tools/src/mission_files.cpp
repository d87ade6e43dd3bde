#include "mission_files.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "mav_files/atomic_file.hpp"
#include "mav_planner/library_io.hpp"

namespace mav::tools {

namespace {

YAML::Node load(const std::string& path) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

std::string save(const YAML::Node& node, const std::string& path, const std::string& comment) {
  std::ostringstream text;
  text << "# " << comment << "\n" << node << "\n";
  files::write_file_atomically(path, text.str());  // never a half-written file
  return path;
}

/// A verbatim copy of `from` (relative: to the source folder) as out_dir/name, temp then rename.
std::string snapshot(const std::string& src, const std::string& from, const std::string& out_dir, const std::string& name) {
  std::filesystem::path in(from);
  if (in.is_relative()) in = std::filesystem::path(src) / in;
  const std::string to = out_dir + "/" + name;
  const std::string tmp = files::tmp_path_for(to);
  std::error_code ec;
  std::filesystem::copy_file(in, tmp, std::filesystem::copy_options::overwrite_existing, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error(in.string() + ": cannot be copied to " + to);
  }
  files::commit(tmp, to);
  return to;
}

YAML::Node xy(const Eigen::Vector2d& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  n.push_back(v.x());
  n.push_back(v.y());
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

}  // namespace

FlightFiles write_flight_files(const MissionSpec& m, const std::string& src, const std::string& out_dir, int domain_id,
                               const FlightTransport& transport, const FlightExtras& extras) {
  std::filesystem::create_directories(out_dir);
  const std::string why = "written by mav fly --mission " + m.file;
  FlightFiles f;

  YAML::Node world = load(m.world_file);
  if (m.seed) world["seed"] = *m.seed;
  f.world = save(world, out_dir + "/world.yaml", why + " (the world of " + m.world_file + ")");

  YAML::Node sim = load(src + "/config/sim/sim.yaml");
  sim["world"] = f.world;
  YAML::Node wind = sim["simulation"]["wind"];
  if (m.seed) wind["seed"] = *m.seed;
  if (!m.wind) {
    YAML::Node zero(YAML::NodeType::Sequence);
    for (int i = 0; i < 3; ++i) zero.push_back(0.0);
    zero.SetStyle(YAML::EmitterStyle::Flow);
    wind["mean_world_mps"] = zero;
    wind["gusts"]["enabled"] = false;
  }
  // The safety pilot (part of the simulator, never of the flight software) counts interventions.
  sim["simulation"]["safety_pilot"]["enabled"] = true;
  // A vehicle that hovers for 15 s without getting anywhere (in front of an obstacle it will not
  // pass) is helped on by the pilot too, and that counts as an intervention.
  sim["simulation"]["safety_pilot"]["stuck_after_s"] = 15.0;
  f.sim = save(sim, out_dir + "/sim.yaml", why);

  YAML::Node sensors = load(src + "/config/sensors/sim.yaml");
  sensors["world"] = f.world;
  // The erasure-coded shards of the video are for the radio link (the VO takes them there); with
  // every host on one machine nobody reads them, and they were a third of all samples (590 a
  // second) in a recording of the flight.
  if (transport.link.empty()) sensors["video_fec"] = false;
  f.sensors = save(sensors, out_dir + "/sensors.yaml", why);

  YAML::Node planner = load(src + "/config/planner/planner.yaml");
  planner["goal_w_m"] = xy(m.goal_w_m);
  planner["planner"]["speed_mps"] = m.speed_mps;
  if (!m.planner_library.empty()) planner["library"] = m.planner_library;
  const std::string library = planner["library"].as<std::string>();
  if (std::filesystem::path(library).is_relative()) planner["library"] = src + "/" + library;
  // The planner's clearance grid and the mapper's obstacle box reach past the library's farthest
  // sample by the vehicle's radius and margin (a longer library for a faster mission needs more).
  const double reach_m = planner::load_library(planner["library"].as<std::string>()).max_reach_m;
  const double needed_m = std::ceil(reach_m + 1.0);
  YAML::Node grid = planner["planner"]["grid"];
  if (!grid["half_extent_m"] || grid["half_extent_m"].as<double>() < needed_m) grid["half_extent_m"] = needed_m;
  f.planner = save(planner, out_dir + "/planner.yaml", why);
  YAML::Node mapper = load(src + "/config/mapper/mapper.yaml");
  if (!mapper["obstacles_half_xy_m"] || mapper["obstacles_half_xy_m"].as<double>() < needed_m)
    mapper["obstacles_half_xy_m"] = needed_m;
  const std::string mapper_file = save(mapper, out_dir + "/mapper.yaml", why);

  YAML::Node deploy = load(src + "/deploy/all_in_one.yaml");
  deploy["domain"] = domain_id;
  if (!transport.transport.empty()) deploy["transport"] = transport.transport;
  if (!transport.security_dir.empty()) deploy["security"] = std::filesystem::absolute(transport.security_dir).string();
  if (!transport.link.empty()) {
    // The emulated radio link between the vehicle side and the base station (issue: lossy link).
    deploy["transport"] = "lossy-udp";
    deploy["link"] = transport.link;
    for (auto host : deploy["hosts"]) host.second.remove("transport");
  }
  if (transport.lockstep) {
    // Every component but the monitor (a viewer) in the loop. None restarts: a restarted member
    // starts its sample counts at zero, and the simulator would wait for it for ever.
    YAML::Node members(YAML::NodeType::Sequence);
    for (auto host : deploy["hosts"]) {
      for (auto c : host.second["components"]) {
        const std::string name = c["component"].as<std::string>();
        if (name == "monitor") continue;
        c["args"].push_back("--lockstep");
        c["restart"] = "never";
        c.remove("max_restarts");
        if (name != "sim") members.push_back(c["name"].as<std::string>());
      }
    }
    members.SetStyle(YAML::EmitterStyle::Flow);
    sim["mode"] = "lockstep";
    sim["lockstep_components"] = members;
    f.sim = save(sim, out_dir + "/sim.yaml", why + ", lockstep");
  }
  // Every config the flight uses is copied into its folder and flown from there: the folder
  // records exactly what flew, and editing config/ during a campaign changes no later flight.
  const std::string qos = transport.qos_file.empty() ? deploy["qos"].as<std::string>()
                                                     : std::filesystem::absolute(transport.qos_file).string();
  deploy["qos"] = snapshot(src, qos, out_dir, "qos.xml");
  for (auto host : deploy["hosts"]) {
    for (auto c : host.second["components"]) {
      const std::string name = c["component"].as<std::string>();
      if (name == "sim") c["config"] = f.sim;
      else if (name == "sensors") c["config"] = f.sensors;
      else if (name == "planner") c["config"] = f.planner;
      else if (name == "mapper") c["config"] = mapper_file;
      else if (name == "monitor" && !transport.link.empty() && c["config"]) {
        // On the base station, watching the sensors would pull the raw front camera (37 Mbit/s)
        // and the IMU across the radio; the heartbeats' counters report their rates anyway.
        std::filesystem::path from(c["config"].as<std::string>());
        if (from.is_relative()) from = std::filesystem::path(src) / from;
        YAML::Node monitor = load(from.string());
        monitor["watch_sensors"] = false;
        c["config"] = save(monitor, out_dir + "/" + c["name"].as<std::string>() + ".yaml", why + ", no sensor streams across the lossy link");
      } else if (name == "direct_vo" && !transport.link.empty() && c["config"]) {
        // Across the emulated radio the frames come as erasure-coded shards (the sensors'
        // video_fec): a whole 50 kB frame would need every one of its ~38 datagrams.
        std::filesystem::path from(c["config"].as<std::string>());
        if (from.is_relative()) from = std::filesystem::path(src) / from;
        YAML::Node vo = load(from.string());
        vo["input"] = "compressed_fec";
        c["config"] = save(vo, out_dir + "/" + c["name"].as<std::string>() + ".yaml", why + ", video over the lossy link");
      }
      else if (c["config"]) c["config"] = snapshot(src, c["config"].as<std::string>(), out_dir, c["name"].as<std::string>() + ".yaml");
      if (name == "mapper" || name == "planner") {
        YAML::Node args = c["args"];
        args.push_back("--mode");
        args.push_back(m.mode);
      }
    }
  }
  if (extras.view) {
    // On the base station, after every pipeline component (so it stops first). Ports 0: any
    // free ones (parallel flights never collide), named in viewer_urls.txt once it listens. Not
    // a lockstep member: like the monitor it only watches.
    YAML::Node entry;
    entry["name"] = "viewer";
    entry["component"] = "viewer";
    entry["config"] = snapshot(src, "config/viewer/viewer.yaml", out_dir, "viewer.yaml");
    YAML::Node args(YAML::NodeType::Sequence);
    for (const char* a : {"--use-sim-time", "--http-port", "0", "--ws-port", "0", "--url-file"}) args.push_back(a);
    args.push_back(std::filesystem::absolute(out_dir + "/viewer_urls.txt").string());
    entry["args"] = args;
    entry["restart"] = "never";
    YAML::Node host = deploy["hosts"]["base_station"] ? deploy["hosts"]["base_station"] : deploy["hosts"].begin()->second;
    host["components"].push_back(entry);
  }
  if (extras.record) {
    // First of the first host: the launcher starts it before any publisher (it discovers each
    // topic as it appears) and stops it last (children stop last started first).
    YAML::Node rec;
    rec["out"] = std::filesystem::absolute(out_dir + "/flight.mcap").string();
    YAML::Node entry;
    entry["name"] = "recorder";
    entry["component"] = "recorder";
    entry["config"] = save(rec, out_dir + "/recorder.yaml", why + ": every topic of the flight");
    entry["restart"] = "never";
    YAML::Node first_host = deploy["hosts"].begin()->second;
    YAML::Node components(YAML::NodeType::Sequence);
    components.push_back(entry);
    for (auto c : first_host["components"]) components.push_back(c);
    first_host["components"] = components;
  }
  f.deploy = save(deploy, out_dir + "/deploy.yaml", why + ": every host on this machine, mode " + m.mode);
  return f;
}

}  // namespace mav::tools
