#pragma once
// From a validated deploy file to the exact processes to run: host selection, command-line
// overrides and the standard arguments every component receives.
//
// A separate step so that --dry-run prints exactly what the supervisor would exec.
#include "mav_launch/deploy_file.hpp"
#include "mav_launch/process_spec.hpp"

#include <optional>
#include <string>
#include <vector>

namespace mav::launch {

/// Command-line values that win over the deploy file.
struct LaunchOverrides {
  std::optional<int> domain;             ///< replaces `domain`
  std::optional<std::string> transport;  ///< replaces `transport` of the file and of every host
  std::optional<std::string> vehicle;    ///< replaces `vehicle`
  /// `mav launch --link SPEC`: replaces the link of every host ("off": no emulation). A link
  /// switches every host to lossy-udp, so --link with another --transport is refused.
  std::optional<std::string> link;
};

/// Throws mav::config::ConfigError (file "command line", key "--domain" etc.) for an override
/// outside what a deploy file would accept, so both sources are held to the same rules.
void validate_overrides(const LaunchOverrides& overrides);

/// The processes of `hosts` (all hosts of the file when empty), in file order. Each gets
/// `--config <abs> --domain <N> --transport <t> [--qos <abs>] --vehicle <id> --host <host>
/// [--link <spec>] [--security <abs>]` and then its extra args; --link only on a lossy-udp host
/// with a link, --security when the file has `security`. An
/// unknown host throws ConfigError naming the file, key 'hosts' and the hosts the file has.
std::vector<ProcessSpec> plan_launch(const DeployFile& deploy, const std::vector<std::string>& hosts,
                                     const LaunchOverrides& overrides);

/// `s` quoted for a POSIX shell; left bare when it only holds characters no shell treats
/// specially, so dry-run output stays readable.
std::string shell_quote(const std::string& s);

/// The process as one shell command line: `env K=V ... argv...`, every word quoted.
std::string command_line(const ProcessSpec& process);

}  // namespace mav::launch
