#include "mav_security/access_table.hpp"

#include <fnmatch.h>

#include <stdexcept>

namespace mav::security {

namespace {

// Every host publishes its components' heartbeats and, in lockstep, their step acknowledgements
// (runtime component.cpp, lockstep_member.cpp), and follows the simulator's clock.
constexpr std::string_view kStatus = "rt/*/status";
constexpr std::string_view kStepAck = "rt/*/sim/step_done";
constexpr std::string_view kClock = "rt/clock";

using Patterns = std::vector<std::string_view>;

// The sensor streams (sensors node: sim, camera and EuRoC backends; the video publisher adds the
// erasure-coded shards on <topic>_fec).
const Patterns& sensor_outputs() {
  static const Patterns p = {"rt/*/camera/front/image_raw", "rt/*/camera/front/image_raw/compressed",
                             "rt/*/camera/front/image_raw/compressed_fec", "rt/*/camera/front/camera_info",
                             "rt/*/camera/down/image_raw", "rt/*/camera/down/camera_info",
                             "rt/*/sim/depth", "rt/*/imu", "rt/*/range"};
  return p;
}

Patterns concat(Patterns a, const Patterns& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

}  // namespace

const std::vector<HostAccess>& host_access_table() {
  static const std::vector<HostAccess> table = {
      {"vehicle",
       "sensors, state_estimator, controller",
       concat({kStatus, kStepAck,
               "rt/*/state", "rt/*/odom",                     // state estimator
               "rt/*/control/attitude", "rt/*/control/wind"},  // controller
              sensor_outputs()),
       {
           kClock,
           "rt/*/sim/ground_truth",  // sensors (simulator backend renders the truth)
           "rt/*/camera/down/camera_info", "rt/*/camera/down/image_raw", "rt/*/imu", "rt/*/range",  // estimator
           "rt/*/state", "rt/*/plan/trajectory",  // controller: what to fly comes from the base station
       }},
      {"base_station",
       "direct_vo, mapper, planner, monitor",
       {
           kStatus, kStepAck,
           "rt/*/vo/pose", "rt/*/vo/pose_stamped", "rt/*/vo/depth",  // direct VO
           "rt/*/map/obstacles", "rt/*/map/octomap",                 // mapper
           "rt/*/plan/trajectory", "rt/*/plan/path",                 // planner
       },
       {
           kClock, kStatus,  // monitor: every component's heartbeat
           "rt/*/camera/front/camera_info", "rt/*/camera/front/image_raw", "rt/*/camera/front/image_raw/compressed",
           "rt/*/camera/front/image_raw/compressed_fec", "rt/*/imu", "rt/*/state",  // direct VO, monitor
           "rt/*/vo/depth", "rt/*/sim/ground_truth", "rt/*/sim/depth",            // mapper (truth modes: sim only)
           "rt/*/map/obstacles",                                                   // planner
       }},
      {"sim",
       "sim (and the sensor models where they run beside it)",
       concat({kStatus, kStepAck,
               kClock, "rt/*/sim/ground_truth", "rt/*/sim/collisions", "rt/*/sim/interventions"},  // simulator
              sensor_outputs()),
       {
           "rt/*/control/attitude",  // the airframe flies the controller's commands
           kStepAck,                 // lockstep coordinator
           kClock, "rt/*/sim/ground_truth",  // sensor models on this host
       }},
      {"observer",
       "tools that only listen: mav fly's flight watch, mav record and mav topic on an operator's machine",
       {},  // publishes nothing: it cannot command, spoof a sensor or fake a heartbeat
       {"rt/*"}},
  };
  return table;
}

const HostAccess* find_host_access(std::string_view host) {
  for (const auto& row : host_access_table()) {
    if (row.host == host) return &row;
  }
  return nullptr;
}

std::string known_host_names() {
  std::string out;
  for (const auto& row : host_access_table()) {
    if (!out.empty()) out += '|';
    out.append(row.host);
  }
  return out;
}

std::string_view to_string(Protection protection) {
  switch (protection) {
    case Protection::kNone: return "NONE";
    case Protection::kSign: return "SIGN";
    case Protection::kEncrypt: return "ENCRYPT";
  }
  return "NONE";
}

Protection parse_protection(std::string_view text) {
  for (Protection p : {Protection::kNone, Protection::kSign, Protection::kEncrypt}) {
    if (text == to_string(p)) return p;
  }
  throw std::invalid_argument("protection kind must be NONE|SIGN|ENCRYPT, got '" + std::string(text) + "'");
}

std::vector<TopicProtectionRule> topic_protection_rules(Protection simulation_topics, Protection flight_metadata) {
  using P = Protection;
  const P sim = simulation_topics;
  const P meta = flight_metadata;
  // Bulk streams are encrypted too. They were signed only (GMAC, data and metadata SIGN: video
  // and depth of a forest are not secret, what matters is that nobody can feed the VO forged
  // frames), but Fast DDS 2.9 fails to decode signed payloads of reliable and asynchronous
  // writers ("Error decoding encoded payload", session 9: camera_info never arrived, 1 JPEG in
  // 5, no obstacle map reached the planner, a secured flight hovered blind), while the same
  // writers encrypted (AES-GCM, which authenticates as well) deliver everything. The cost of
  // encrypting them is measured in docs/results.md.
  //
  // The simulator's streams exist only on a test rig; by default they are access-controlled but
  // not protected per message: the 200 Hz clock and ground truth reach most processes, and
  // per-message crypto on them was a large part of a secured simulated mission's cost, which
  // a real vehicle would not pay (`mav security init --simulation-topics ENCRYPT` protects them
  // too). rt/*/sim/depth must precede rt/*/sim/* (the first matching rule applies).
  return {
      {"rt/*/camera/*", P::kEncrypt, meta, "camera images, video and its shards"},
      {"rt/*/vo/depth", P::kEncrypt, meta, "depth maps"},
      {"rt/*/map/*", P::kEncrypt, meta, "occupancy and obstacle maps"},
      {"rt/*/sim/depth", sim, sim, "simulated ground-truth depth images (simulation only)"},
      {"rt/*/control/*", P::kEncrypt, meta, "attitude commands and wind estimate"},
      {"rt/*/plan/*", P::kEncrypt, meta, "trajectories and planned paths"},
      {"rt/*/state", P::kEncrypt, meta, "vehicle state"},
      {"rt/*/odom", P::kEncrypt, meta, "odometry"},
      {"rt/*/sim/*", sim, sim, "simulator truth, events and lockstep acknowledgements (simulation only)"},
      {"rt/clock", sim, sim, "simulated clock, lockstep ticks (simulation only)"},
      {"rt/*/status", P::kEncrypt, meta, "heartbeats"},
      {"*", P::kEncrypt, meta, "everything else (IMU, range, VO pose, tools): confidential by default"},
  };
}

TopicProtectionRule protection_for(std::string_view topic, Protection simulation_topics, Protection flight_metadata) {
  const std::vector<TopicProtectionRule> rules = topic_protection_rules(simulation_topics, flight_metadata);
  for (const auto& rule : rules) {
    if (topic_matches(rule.topic_expression, topic)) return rule;
  }
  return rules.back();
}

bool topic_matches(std::string_view pattern, std::string_view topic) {
  const std::string p(pattern), t(topic);
  return ::fnmatch(p.c_str(), t.c_str(), FNM_NOESCAPE) == 0;
}

namespace {

bool any_matches(const std::vector<std::string_view>& patterns, std::string_view topic) {
  for (const auto& p : patterns) {
    if (topic_matches(p, topic)) return true;
  }
  return false;
}

}  // namespace

bool may_publish(std::string_view host, std::string_view topic) {
  const HostAccess* row = find_host_access(host);
  return row != nullptr && any_matches(row->publish, topic);
}

bool may_subscribe(std::string_view host, std::string_view topic) {
  const HostAccess* row = find_host_access(host);
  return row != nullptr && any_matches(row->subscribe, topic);
}

}  // namespace mav::security
