#pragma once
// The deploy file: which components run on which host, with which config and restart policy.
//
// One YAML file per deployment (deploy/all_in_one.yaml, deploy/two_hosts.yaml, ...) so that a
// flight and a bench test differ only in the file named on the command line. Everything is
// validated on load, with errors that name the file and the key path, because a typo found in
// the field after take-off is far more expensive than one refused at launch.
//
// Transports: `transport: shm|udp|tcp|lossy-udp` at the top (default of every host) or per host.
// lossy-udp emulates the radio link between the vehicle side (hosts sim, vehicle) and the base
// station (host base_station): `link: "loss=10,delay_ms=20,jitter_ms=5,rate_mbps=10,burst=3"`
// at the top (every lossy-udp host) or per lossy-udp host (mav_runtime/link_emulation.hpp).
//
// DDS Security: `security: DIR` at the top (a directory made by `mav security init`, relative
// paths resolved like config paths) gives every component `--security DIR`: each authenticates
// as its host, with the host's permissions (mav_security/access_table.hpp).
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace mav::config {
class Node;
}

namespace mav::launch {

/// What to do when a component exits on its own (not because the launcher stopped it).
enum class RestartPolicy { never, on_failure, always };

/// "never", "on-failure" or "always", as written in the deploy file.
std::string_view to_string(RestartPolicy policy);

/// Restart behaviour of one component instance.
struct RestartSpec {
  RestartPolicy policy = RestartPolicy::never;
  int max_restarts = 5;        ///< restarts before giving up, [0, 1000]
  double backoff_s = 0.5;      ///< delay before the first restart; doubles per restart
  double backoff_max_s = 8.0;  ///< cap of the doubling
};

/// One component instance of a host, with every path already absolute.
struct ComponentSpec {
  std::string name;        ///< unique instance name, also the log prefix
  std::string component;   ///< component kind: runs <bin_dir>/mav_<component>
  std::filesystem::path executable;  ///< absolute path of mav_<component>
  std::filesystem::path config;      ///< absolute path of the component's YAML config
  RestartSpec restart;
  std::vector<std::string> args;  ///< extra arguments after the standard ones
  std::vector<std::pair<std::string, std::string>> env;  ///< extra environment, in file order
  std::string key;  ///< key path in the deploy file ("hosts.vehicle.components[0]"), for messages
};

/// A host of the deployment: a machine (or, for all-in-one, a group) running components.
struct HostSpec {
  std::string name;
  std::string transport;  ///< effective transport: the host override or the file default
  std::vector<ComponentSpec> components;
  /// Effective link emulation of a lossy-udp host, as a canonical spec ("loss=10,delay_ms=20"):
  /// the host's `link:` or the file's; empty for none.
  std::string link;
};

/// A whole validated deploy file.
struct DeployFile {
  std::string file;        ///< the name used in messages (as the user gave it)
  int domain = 0;          ///< default DDS domain, [0, 230]
  std::string transport = "shm";  ///< default transport of every host: shm|udp|tcp|lossy-udp
  /// Default link emulation of the lossy-udp hosts (canonical spec; empty: none). The link is
  /// emulated between the vehicle side (sim, vehicle) and the base station only.
  std::string link;
  std::filesystem::path qos;      ///< absolute Fast DDS XML profiles file; empty when not given
  std::string vehicle = "mav1";   ///< vehicle id, also the topic namespace
  /// Absolute DDS Security directory with a folder per host of the file; empty: security off.
  std::filesystem::path security;
  std::vector<HostSpec> hosts;    ///< in file order
};

/// Where relative paths point and where the component executables live.
struct DeployPaths {
  std::filesystem::path root;     ///< repo root: base of relative config, qos and security paths
  std::filesystem::path bin_dir;  ///< directory holding the mav_<component> executables
};

/// The transports a deploy file or the command line may name, for validation and messages.
const std::vector<std::string>& known_transports();

/// The transport that emulates the radio link, and that a `link` needs.
inline constexpr const char* kLossyTransport = "lossy-udp";

/// The host names a lossy-udp host may have ("sim|vehicle|base_station"): the emulation tells
/// the two ends of the link apart by them.
std::string lossy_host_names();

/// Component kinds present in `bin_dir`: every executable mav_<kind>, sorted, without `mav`
/// itself. Used to tell a typo in `component:` from a component that was not built.
std::vector<std::string> available_components(const std::filesystem::path& bin_dir);

/// Validates a parsed deploy file; throws mav::config::ConfigError naming the key on the first
/// problem (unknown key, bad value, duplicate name, missing config file, unknown component).
DeployFile parse_deploy(const config::Node& root, const DeployPaths& paths);

/// Reads and validates `path`. `display_name` stands in for the path in messages (the path as
/// the user typed it); empty means `path` itself.
DeployFile load_deploy_file(const std::filesystem::path& path, const DeployPaths& paths,
                            const std::string& display_name = "");

}  // namespace mav::launch
