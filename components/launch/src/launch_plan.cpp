#include "mav_launch/launch_plan.hpp"

#include "mav_config/config.hpp"
#include "mav_runtime/link_emulation.hpp"
#include "mav_runtime/link_hosts.hpp"

#include <algorithm>
#include <cctype>
#include <string_view>

namespace mav::launch {

namespace {

constexpr const char* kCommandLine = "command line";

std::string join(const std::vector<std::string>& items, const std::string& sep) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : sep) + s;
  return out;
}

bool contains(const std::vector<std::string>& items, const std::string& s) {
  return std::find(items.begin(), items.end(), s) != items.end();
}

/// The command line's link in canonical form ("" for "off"); validate_overrides() checked it.
std::string override_link(const LaunchOverrides& o) {
  const auto options = runtime::parse_link_spec(*o.link);
  return options.enabled() ? runtime::to_link_spec(options) : "";
}

/// A host's transport and link after the command line: --transport wins, a --link (not "off")
/// switches the host to lossy-udp, and --link replaces the host's link.
struct HostLink {
  std::string transport;
  std::string link;  // only for lossy-udp
};

HostLink effective_link(const HostSpec& host, const LaunchOverrides& o) {
  HostLink out{host.transport, host.link};
  if (o.link) out.link = override_link(o);
  if (o.transport) {
    out.transport = *o.transport;
  } else if (o.link && !out.link.empty()) {
    out.transport = kLossyTransport;
  }
  if (out.transport != kLossyTransport) out.link.clear();
  return out;
}

std::vector<std::string> standard_args(const DeployFile& deploy, const HostSpec& host,
                                       const ComponentSpec& c, const LaunchOverrides& o) {
  const HostLink hl = effective_link(host, o);
  std::vector<std::string> argv{c.executable.string(),
                                "--config", c.config.string(),
                                "--domain", std::to_string(o.domain.value_or(deploy.domain)),
                                "--transport", hl.transport};
  if (!deploy.qos.empty()) {
    argv.insert(argv.end(), {"--qos", deploy.qos.string()});
  }
  argv.insert(argv.end(), {"--vehicle", o.vehicle.value_or(deploy.vehicle), "--host", host.name});
  if (!hl.link.empty()) argv.insert(argv.end(), {"--link", hl.link});
  if (!deploy.security.empty()) argv.insert(argv.end(), {"--security", deploy.security.string()});
  argv.insert(argv.end(), c.args.begin(), c.args.end());
  return argv;
}

}  // namespace

void validate_overrides(const LaunchOverrides& o) {
  if (o.domain && (*o.domain < 0 || *o.domain > 230)) {
    throw config::ConfigError(kCommandLine, "--domain", "an integer in [0, 230]", std::to_string(*o.domain));
  }
  if (o.transport && !contains(known_transports(), *o.transport)) {
    throw config::ConfigError(kCommandLine, "--transport", "one of " + join(known_transports(), "|"),
                              "'" + *o.transport + "'");
  }
  if (o.link) {
    runtime::LinkEmulationOptions link;
    try {
      link = runtime::parse_link_spec(*o.link);
    } catch (const runtime::LinkSpecError& e) {
      throw config::ConfigError(kCommandLine, "--link", runtime::link_spec_help(),
                                "'" + *o.link + "' (" + e.reason() + ")");
    }
    if (link.enabled() && o.transport && *o.transport != kLossyTransport) {
      throw config::ConfigError(kCommandLine, "--link",
                                std::string("--transport ") + kLossyTransport +
                                    " or no --transport (a link runs every host on " + kLossyTransport + ")",
                                "'" + *o.link + "' with --transport " + *o.transport);
    }
  }
  if (o.vehicle) {
    const std::string& v = *o.vehicle;
    const bool ok = !v.empty() && !std::isdigit(static_cast<unsigned char>(v.front())) &&
                    std::all_of(v.begin(), v.end(), [](unsigned char c) { return std::isalnum(c) || c == '_'; });
    if (!ok) {
      throw config::ConfigError(kCommandLine, "--vehicle",
                                "a vehicle id of letters, digits and '_', not starting with a digit", "'" + v + "'");
    }
  }
}

std::vector<ProcessSpec> plan_launch(const DeployFile& deploy, const std::vector<std::string>& hosts,
                                     const LaunchOverrides& overrides) {
  validate_overrides(overrides);
  std::vector<std::string> names;
  for (const auto& h : deploy.hosts) names.push_back(h.name);
  for (const auto& wanted : hosts) {
    if (!contains(names, wanted)) {
      throw config::ConfigError(deploy.file, "hosts", "a host of this file (one of " + join(names, "|") + ")",
                                "'" + wanted + "'");
    }
  }

  std::vector<ProcessSpec> out;
  for (const auto& host : deploy.hosts) {
    if (!hosts.empty() && !contains(hosts, host.name)) continue;
    if (effective_link(host, overrides).transport == kLossyTransport) {
      try {
        runtime::host_block(host.name);
      } catch (const std::invalid_argument&) {
        throw config::ConfigError(deploy.file, "hosts." + host.name,
                                  "a host named " + lossy_host_names() + " to run on " + kLossyTransport +
                                      " (it tells the two ends of the radio link apart by host name)",
                                  "'" + host.name + "'");
      }
    }
    for (const auto& c : host.components) {
      out.push_back(ProcessSpec{c.name, standard_args(deploy, host, c, overrides), c.env, c.restart, host.name});
    }
  }
  return out;
}

std::string shell_quote(const std::string& s) {
  const bool bare = !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) {
    return std::isalnum(c) || std::string_view("@%_+=:,./-").find(static_cast<char>(c)) != std::string_view::npos;
  });
  if (bare) return s;
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string command_line(const ProcessSpec& process) {
  std::string out;
  if (!process.env.empty()) {
    out = "env";
    for (const auto& [k, v] : process.env) out.append(" ").append(shell_quote(k + "=" + v));
  }
  for (const auto& a : process.argv) {
    if (!out.empty()) out.append(" ");
    out.append(shell_quote(a));
  }
  return out;
}

}  // namespace mav::launch
