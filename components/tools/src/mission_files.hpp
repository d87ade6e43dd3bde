#pragma once
// The files of one mission flight, written into its output folder: the world (with the
// mission's seed), the simulator's and the sensors' configs (that world, the mission's wind,
// the safety pilot on), the planner's config (goal, speed) and a deploy file of every host with
// the mode passed to the mapper and the planner. Each is the shipped config with the mission's
// changes, and every other component config and the QoS file are copied verbatim, so the folder
// is what flew and a flight can be re-run by hand with `mav launch <out>/deploy.yaml`.
#include <string>

#include "mission_spec.hpp"

namespace mav::tools {

struct FlightFiles {
  std::string deploy, world, sim, sensors, planner;
};

/// How the flight's processes talk, when not the shipped deploy file's way (shared memory and
/// config/qos/profiles.xml): empty fields keep it.
struct FlightTransport {
  std::string transport;  ///< shm | udp | tcp | lossy-udp (the launcher checks it)
  std::string qos_file;   ///< Fast DDS XML profiles
  std::string link;       ///< link emulation spec (mav_runtime/link_emulation.hpp): every host on lossy-udp
  /// The simulator in lockstep with every flight component (mav_runtime/lockstep.hpp): the same
  /// seed gives the same flight on any machine.
  bool lockstep = false;
  /// DDS Security directory for every host (the deploy file's `security:`); "" = off.
  std::string security_dir;
};

/// Components a flight adds to the shipped deploy file.
struct FlightExtras {
  /// The recorder (mav_recorder) first of all, so it stops last, writing every topic into
  /// <out_dir>/flight.mcap.
  bool record = false;
  /// The live viewer on the base station, on free ports (parallel flights never collide); it
  /// writes its URLs into <out_dir>/viewer_urls.txt once it listens.
  bool view = false;
};

/// Throws std::runtime_error naming the file when one cannot be read or written.
FlightFiles write_flight_files(const MissionSpec& mission, const std::string& source_dir, const std::string& out_dir,
                               int domain_id, const FlightTransport& transport = {}, const FlightExtras& extras = {});

}  // namespace mav::tools
