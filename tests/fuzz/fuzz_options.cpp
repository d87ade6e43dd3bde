// Harness: fuzzed YAML into every component's options loader, the code each node runs on its
// config file at start-up. The first byte picks the loader (kLoaders below), the rest is YAML
// text. A node's loader (SimNodeOptions, ...) gets the document root, as its node does; each
// library's loader also gets every mapping in the document down to three levels, so a whole
// config file as a seed reaches the sections its library reads (`simulation.quadrotor`, ...).
//
// A loader must return or throw ConfigError (mav_config: file, key, expected, got), the one
// error a node reports as a config problem. Anything else escaping is a finding.
#include <string>
#include <vector>

#include "controller_node_options.hpp"
#include "estimator_node_options.hpp"
#include "fuzz_support.hpp"
#include "mapper_node_options.hpp"
#include "mav_config/config.hpp"
#include "mav_controller/controller.hpp"
#include "mav_controller/linear_model.hpp"
#include "mav_controller/sysid.hpp"
#include "mav_controller/trajectory_check.hpp"
#include "mav_controller/wind_estimator.hpp"
#include "mav_direct_vo/direct_tracker.hpp"
#include "mav_direct_vo/direct_vo.hpp"
#include "mav_link_fec/frame_fec.hpp"
#include "mav_mapper/mapper_options.hpp"
#include "mav_mcap/writer_options.hpp"
#include "mav_monitor/health_table.hpp"
#include "mav_planner/collision_grid.hpp"
#include "mav_planner/library.hpp"
#include "mav_planner/planner.hpp"
#include "mav_recorder/recorder_options.hpp"
#include "mav_semidense/depth_map_options.hpp"
#include "mav_sensors/euroc_dataset.hpp"
#include "mav_sensors/euroc_player.hpp"
#include "mav_sensors/live_camera.hpp"
#include "mav_sensors/sim_imu.hpp"
#include "mav_sensors/sim_range.hpp"
#include "mav_sensors/sim_sensor_suite.hpp"
#include "mav_sim/autopilot_guard.hpp"
#include "mav_sim/dryden.hpp"
#include "mav_sim/gusts.hpp"
#include "mav_sim/quadrotor_params.hpp"
#include "mav_sim/safety_pilot.hpp"
#include "mav_sim/simulation.hpp"
#include "mav_sim/wind.hpp"
#include "mav_state_estimator/estimator_options.hpp"
#include "mav_world/forest_options.hpp"
#include "mav_world/pinhole_camera.hpp"
#include "mav_world/render_options.hpp"
#include "planner_node_options.hpp"
#include "sensors_options.hpp"
#include "sim_node_options.hpp"
#include "vo_node_options.hpp"

namespace {

using mav::config::Node;

struct Loader {
  const char* name;
  bool node_level;  ///< a node's whole-file loader (root only) or a library's section loader
  void (*load)(const Node& n, const std::string& source_dir);
};

#define MAV_NODE(T, expr) {#T, true, [](const Node& n, const std::string& src) { (void)src; (void)(expr); }}
#define MAV_LIB(T) {#T, false, [](const Node& n, const std::string&) { (void)T::from_config(n); }}

// Index = selector byte (mod size): append only, the committed seeds name loaders by index.
const std::vector<Loader> kLoaders = {
    MAV_NODE(mav::sim::SimNodeOptions, mav::sim::SimNodeOptions::from_config(n, src)),
    MAV_NODE(mav::sensors::SensorsOptions, mav::sensors::SensorsOptions::from_config(n, src)),
    MAV_NODE(mav::state_estimator::EstimatorNodeOptions, mav::state_estimator::EstimatorNodeOptions::from_config(n)),
    MAV_NODE(mav::controller::ControllerNodeOptions, mav::controller::ControllerNodeOptions::from_config(n, src)),
    MAV_NODE(mav::direct_vo::VoNodeOptions, mav::direct_vo::VoNodeOptions::from_config(n)),
    MAV_NODE(mav::mapper::MapperNodeOptions, mav::mapper::MapperNodeOptions::from_config(n)),
    MAV_NODE(mav::planner::PlannerNodeOptions, mav::planner::PlannerNodeOptions::from_config(n, src)),
    MAV_NODE(mav::monitor::MonitorOptions, mav::monitor::MonitorOptions::from_config(n)),
    MAV_NODE(mav::recorder::RecorderOptions, mav::recorder::RecorderOptions::from_config(n)),
    MAV_NODE(mav::world::ForestOptions, mav::world::ForestOptions::from_config(n)),
    MAV_NODE(mav::controller::LinearModel, mav::controller::LinearModel::from_config(n)),
    MAV_LIB(mav::controller::ControllerOptions),
    MAV_LIB(mav::controller::SysIdOptions),
    MAV_LIB(mav::controller::TrajectoryCheckOptions),
    MAV_LIB(mav::controller::WindEstimatorOptions),
    MAV_LIB(mav::direct_vo::TrackerOptions),
    MAV_LIB(mav::direct_vo::DirectVoOptions),
    MAV_LIB(mav::link_fec::FecOptions),
    MAV_LIB(mav::mapper::MapperOptions),
    // Documented: validate() (called by from_config) throws std::invalid_argument.
    {"mav::mcap::WriterOptions", false,
     [](const Node& n, const std::string&) {
       try {
         (void)mav::mcap::WriterOptions::from_config(n);
       } catch (const std::invalid_argument&) {
       }
     }},
    MAV_LIB(mav::planner::CollisionGridOptions),
    MAV_LIB(mav::planner::LibraryOptions),
    MAV_LIB(mav::planner::PlannerOptions),
    MAV_LIB(mav::semidense::DepthMapOptions),
    MAV_LIB(mav::sensors::EurocReaderOptions),
    MAV_LIB(mav::sensors::PlayerOptions),
    MAV_LIB(mav::sensors::LiveCameraOptions),
    MAV_LIB(mav::sensors::SimImuOptions),
    MAV_LIB(mav::sensors::SimRangeOptions),
    MAV_LIB(mav::sensors::SimSensorsOptions),
    {"mav::sensors::SimCameraOptions", false,
     [](const Node& n, const std::string&) { (void)mav::sensors::SimCameraOptions::from_config(n, {}); }},
    MAV_LIB(mav::sim::GuardOptions),
    MAV_LIB(mav::sim::DrydenOptions),
    MAV_LIB(mav::sim::GustOptions),
    MAV_LIB(mav::sim::QuadrotorParams),
    MAV_LIB(mav::sim::SafetyPilotOptions),
    MAV_LIB(mav::sim::SimulationOptions),
    MAV_LIB(mav::sim::WindOptions),
    MAV_LIB(mav::state_estimator::StateEstimatorOptions),
    MAV_LIB(mav::world::PinholeCamera),
    MAV_LIB(mav::world::RenderOptions),
};

#undef MAV_NODE
#undef MAV_LIB

void load(const Loader& l, const Node& n, const std::string& source_dir) {
  try {
    l.load(n, source_dir);
  } catch (const mav::config::ConfigError&) {
    // the documented refusal
  }
}

/// Every mapping below `n` to `depth` levels, for the section loaders.
void load_sections(const Loader& l, const Node& n, const std::string& source_dir, int depth, int& budget) {
  if (depth == 0 || !n.is_map()) return;
  std::vector<std::string> keys;
  try {
    keys = n.keys();
  } catch (const mav::config::ConfigError&) {
    return;
  }
  for (const std::string& k : keys) {
    if (--budget < 0) return;
    Node child;
    try {
      child = n.child(k, false);
    } catch (const mav::config::ConfigError&) {
      continue;
    }
    if (!child.is_map()) continue;
    load(l, child, source_dir);
    load_sections(l, child, source_dir, depth - 1, budget);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mav::fuzz::Input in{data, size};
  const Loader& l = kLoaders[in.take_byte() % kLoaders.size()];
  Node root;
  try {
    root = Node::from_string(std::string(in.rest_text()), "fuzz.yaml");
  } catch (const mav::config::ConfigError&) {
    return 0;
  }
  static const std::string source_dir = mav::fuzz::source_dir().string();
  load(l, root, source_dir);
  if (!l.node_level) {
    int budget = 32;
    load_sections(l, root, source_dir, 3, budget);
  }
  return 0;
}
