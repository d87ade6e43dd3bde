#pragma once
// One flight of the whole system (`mav fly --mission`), callable by the campaign
// (`mav eval flight --campaign`) as well as from the command line.
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "garbage_injector.hpp"
#include "mav_evaluation/fault_plan.hpp"

namespace mav::tools {

struct MissionFlightRequest {
  std::string mission;                 ///< config/missions/*.yaml
  std::optional<int> seed;             ///< replaces the mission's
  std::string mode;                    ///< empty: the mission's
  std::optional<double> speed_mps, distance_m;
  /// Where speed_mps came from, for the refusal of a speed above the library's design speed.
  std::string speed_source = "command line", speed_key = "--speed";
  std::string out;                     ///< empty: /tmp/mav_flight_<pid>
  int domain = -1;                     ///< -1: derived from the process id
  std::string transport;               ///< empty: the deploy file's (shared memory)
  std::string qos_file;                ///< empty: config/qos/profiles.xml
  std::string link;                    ///< link emulation spec; empty: none
  bool progress = true;                ///< a progress line every 5 s on stderr
  bool handle_signals = true;          ///< Ctrl-C stops the flight (and writes what was flown)
  bool dry_run = false;                ///< write the flight's files and print its command lines only
  bool lockstep = false;               ///< the simulator waits for every component at every step
  bool record = false;                 ///< every topic into <out>/flight.mcap (the recorder component)
  bool view = false;                   ///< the live viewer on the base station; its page's URL is printed
  /// DDS Security directory (`mav security init`, with an "observer" identity for the watch):
  /// every host's components authenticate, sign and encrypt; "" = off.
  std::string security_dir;
  /// Bad samples onto every topic from start_sim_s on (garbage_injector.hpp); empty: none.
  std::optional<GarbageOptions> garbage;
  /// Faults sent through the launcher at their simulated times (realtime flights only: a
  /// lockstep simulator would wait for the killed component for ever).
  std::vector<evaluation::FaultSpec> faults;
  /// End `fault_settle_s` of simulated time after the last fault instead of at the distance.
  bool end_after_faults = false;
  double fault_settle_s = 15.0;
  double max_resume_s = 3.0;           ///< a fault "passes" when the flight resumed within this
};

struct MissionFlightOutcome {
  int exit_code = 0;                   ///< 0: the mission ended as planned and every component cleanly
  nlohmann::ordered_json summary;      ///< the content of summary.json
  std::string out_dir;
};

/// Flies it: writes the flight's files into the output folder, runs every host under the
/// launcher's supervisor, watches over DDS, stops at the distance or time limit, and writes
/// summary.json, topdown.png, the example frames and report.html. Throws config::ConfigError
/// for a bad mission file.
MissionFlightOutcome fly_mission(const MissionFlightRequest& request);

/// The faults' outcomes (summary.json "faults") as a table for people.
void print_fault_table(const nlohmann::ordered_json& faults, double max_resume_s);

/// The one-screen summary of a flight for people.
void print_flight_summary(const nlohmann::ordered_json& summary, const std::string& out_dir);

}  // namespace mav::tools
