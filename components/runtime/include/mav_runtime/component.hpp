#pragma once
// A component is a class with a constructor taking its context and a start/stop lifecycle
// (as in ROS 2 composition); main() is generic: run_component() parses the common flags, loads
// the config, creates the participant, publishes the heartbeat and handles SIGINT/SIGTERM.
#include <functional>
#include <memory>
#include <string>

#include "mav_config/config.hpp"
#include "mav_runtime/clock.hpp"
#include "mav_runtime/counters.hpp"
#include "mav_runtime/log.hpp"
#include "mav_runtime/participant.hpp"
#include "mav_runtime/topics.hpp"

namespace CLI {
class App;
}

namespace mav::runtime {

/// What a component gets from the runtime.
struct ComponentContext {
  std::string instance_name;  // unique per process, e.g. "sensors"
  std::string vehicle_id;     // topic namespace and message key, e.g. "mav1"
  config::Node config;        // the component's YAML (a null node without --config)
  Participant& participant;
  Clock& clock;
  Logger& log;
  Counters& counters;
  /// Started with --lockstep: the simulator waits for this component at every step, inputs
  /// arrive at ticks (lockstep.hpp), and work must be done before the callback returns.
  bool lockstep = false;

  std::string topic(Stream stream) const { return topic_name(vehicle_id, stream); }
};

struct Health {
  bool degraded = false;
  std::string detail;  // why, when degraded
};

class Component {
 public:
  virtual ~Component() = default;
  /// Creates publishers/subscribers and threads. Throws config::ConfigError for bad options.
  virtual void start() = 0;
  /// Stops threads; after it returns no callback of this component runs.
  virtual void stop() = 0;
  virtual Health health() const { return {}; }
  /// True when the component's job is done (playback at its end) and the process may exit.
  virtual bool finished() const { return false; }
  /// Lockstep: runs at every tick after the tick's samples were delivered (a controller's
  /// control step); the tick is acknowledged when it returns.
  virtual void on_lockstep_tick(std::int64_t /*t_ns*/) {}
};

struct ComponentSpec {
  std::string name;     // executable mav_<name>
  std::string summary;  // one line for --help
  /// Adds component-specific flags; values are read by `create` through captured variables.
  std::function<void(CLI::App&)> add_options;
  std::function<std::unique_ptr<Component>(ComponentContext&)> create;
  /// The simulator: with --lockstep it coordinates (stamps its samples itself, defers nothing).
  bool lockstep_coordinator = false;
};

/// The whole main() of a component executable. Exit status: 0 clean stop, 2 bad command line or
/// configuration (one line on stderr naming file, key and allowed values), 1 runtime failure.
int run_component(int argc, char** argv, const ComponentSpec& spec);

}  // namespace mav::runtime
