#include "mav_launch/deploy_file.hpp"

#include "mav_config/config.hpp"
#include "mav_runtime/link_emulation.hpp"
#include "mav_runtime/link_hosts.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <sstream>

namespace mav::launch {

namespace fs = std::filesystem;
using config::ConfigError;
using config::Node;

namespace {

constexpr const char* kPolicyNames[] = {"never", "on-failure", "always"};

/// Instance names become log prefixes and file names of logs: keep them plain.
bool is_plain_name(const std::string& s) {
  if (s.empty()) return false;
  return std::all_of(s.begin(), s.end(), [](unsigned char c) {
    return std::isalnum(c) || c == '_' || c == '-' || c == '.';
  });
}

/// Component kinds become part of an executable path: no slashes or dots, so a deploy file
/// cannot point outside the bin directory.
bool is_identifier(const std::string& s, bool allow_dash) {
  if (s.empty()) return false;
  return std::all_of(s.begin(), s.end(), [&](unsigned char c) {
    return std::isalnum(c) || c == '_' || (allow_dash && c == '-');
  });
}

/// A topic namespace segment: letters, digits and underscores, not starting with a digit.
bool is_topic_segment(const std::string& s) {
  return is_identifier(s, false) && !std::isdigit(static_cast<unsigned char>(s.front()));
}

/// An environment variable name, as POSIX shells accept it.
bool is_env_name(const std::string& s) { return is_topic_segment(s); }

/// The text in single quotes, built by appending: GCC 12 warns falsely (-Wrestrict) on "'" + s + "'".
std::string single_quoted(const std::string& s) {
  std::string out;
  out.reserve(s.size() + 2);
  return out.append(1, '\'').append(s).append(1, '\'');
}

std::string kind_of(const Node& n) {
  if (n.is_map()) return "a mapping";
  if (n.is_sequence()) return "a list";
  if (n.is_null()) return "nothing";
  return single_quoted(n.as_string());
}

std::string join(const std::vector<std::string>& items, const std::string& sep) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : sep) + s;
  return out;
}

std::string format_number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

fs::path resolve(const fs::path& root, const std::string& p) {
  const fs::path path(p);
  return (path.is_absolute() ? path : root / path).lexically_normal();
}

bool is_executable_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
}

/// A path key that must name an existing file; relative paths are resolved against the root.
fs::path require_existing_file(const Node& owner, std::string_view key, const std::string& value,
                               const fs::path& root) {
  const fs::path resolved = resolve(root, value);
  std::error_code ec;
  if (!fs::is_regular_file(resolved, ec)) {
    owner.fail(key, "an existing file (relative paths are resolved against " + root.string() + ")",
               "'" + value + "', which does not exist");
  }
  return resolved;
}

/// The `security` directory: it must exist and hold a credentials folder for every host of the
/// file (made by `mav security init`); the components check the credentials themselves.
fs::path require_security_dir(const Node& root, const std::string& value, const fs::path& base,
                              const std::vector<HostSpec>& hosts) {
  const fs::path dir = resolve(base, value);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    root.fail("security", "an existing directory made by `mav security init` (relative paths are resolved against " +
                              base.string() + ")",
              "'" + value + "', which is not a directory");
  }
  for (const auto& h : hosts) {
    if (!fs::is_directory(dir / h.name, ec)) {
      root.fail("security", "a directory with a credentials folder per host (mav security init --out " + value +
                                " --hosts <the hosts of this file>)",
                "'" + value + "' without '" + h.name + "/'");
    }
  }
  return dir;
}

RestartSpec parse_restart(const Node& c) {
  RestartSpec r;
  const std::string policy = c.get_enum("restart", "never", {kPolicyNames[0], kPolicyNames[1], kPolicyNames[2]});
  r.policy = policy == "always" ? RestartPolicy::always
             : policy == "on-failure" ? RestartPolicy::on_failure
                                      : RestartPolicy::never;
  r.max_restarts = static_cast<int>(c.get_int("max_restarts", r.max_restarts, {0, 1000}));
  r.backoff_s = c.get_double("backoff_s", r.backoff_s, {0, 3600});
  r.backoff_max_s = c.get_double("backoff_max_s", std::max(r.backoff_max_s, r.backoff_s), {0, 3600});
  if (r.backoff_max_s < r.backoff_s) {
    c.fail("backoff_max_s", "a number >= backoff_s (" + format_number(r.backoff_s) + ")",
           format_number(r.backoff_max_s));
  }
  return r;
}

std::vector<std::pair<std::string, std::string>> parse_env(const Node& c) {
  std::vector<std::pair<std::string, std::string>> env;
  if (!c.has("env")) return env;
  const Node e = c.child("env");
  if (!e.is_map()) c.fail("env", "a mapping of variable names to values", kind_of(e));
  for (const auto& k : e.keys()) {
    if (!is_env_name(k)) e.fail(k, "a variable name of letters, digits and '_'", single_quoted(k));
    env.emplace_back(k, e.get_string(k, ""));
  }
  return env;
}

/// Everything the component entries of all hosts share while parsing.
struct ComponentContext {
  const DeployPaths& paths;
  fs::path root;
  std::map<std::string, std::string> used_names;  ///< instance name -> key path of its entry
};

ComponentSpec parse_component(const Node& c, ComponentContext& ctx) {
  if (!c.is_map()) c.fail("", "a mapping with name, component and config", kind_of(c));
  c.reject_unknown_keys({"name", "component", "config", "restart", "max_restarts", "backoff_s",
                         "backoff_max_s", "args", "env"});
  ComponentSpec spec;
  spec.key = c.path();

  spec.component = c.require_string("component");
  if (!is_identifier(spec.component, false)) {
    c.fail("component", "a component name of letters, digits and '_'", single_quoted(spec.component));
  }
  spec.executable = (ctx.paths.bin_dir / ("mav_" + spec.component)).lexically_normal();
  if (!is_executable_file(spec.executable)) {
    const auto available = available_components(ctx.paths.bin_dir);
    const std::string where = " (no executable mav_" + spec.component + " in " + ctx.paths.bin_dir.string() + ")";
    c.fail("component",
           available.empty() ? "a built component, but there is none" + where
                             : "one of the built components " + join(available, "|") + where,
           single_quoted(spec.component));
  }

  spec.name = c.get_string("name", spec.component);
  if (!is_plain_name(spec.name)) c.fail("name", "a name of letters, digits, '_', '-' and '.'", single_quoted(spec.name));
  if (spec.name == "launch") c.fail("name", "a name other than 'launch' (the launcher's own log prefix)", "'launch'");
  if (const auto it = ctx.used_names.find(spec.name); it != ctx.used_names.end()) {
    c.fail("name", "a unique instance name (already used by " + it->second + ")", single_quoted(spec.name));
  }
  ctx.used_names.emplace(spec.name, spec.key);

  spec.config = require_existing_file(c, "config", c.require_string("config"), ctx.root);
  spec.restart = parse_restart(c);
  spec.args = c.get_string_list("args", {});
  spec.env = parse_env(c);
  return spec;
}

/// The canonical form of the `link` spec under `owner`, or `fallback` when the key is absent.
std::string parse_link(const Node& owner, const std::string& fallback) {
  if (!owner.has("link")) return fallback;
  const std::string spec = owner.get_string("link", "");
  try {
    const auto options = runtime::parse_link_spec(spec);
    return options.enabled() ? runtime::to_link_spec(options) : "";
  } catch (const runtime::LinkSpecError& e) {
    owner.fail("link", runtime::link_spec_help(), single_quoted(spec) + " (" + e.reason() + ")");
  }
}

HostSpec parse_host(const Node& hosts, const std::string& name, const DeployFile& file, ComponentContext& ctx) {
  if (!hosts.has(name)) hosts.fail(name, "a mapping with 'components'", "nothing");
  const Node h = hosts.child(name);
  if (!h.is_map()) hosts.fail(name, "a mapping with 'components'", kind_of(h));
  h.reject_unknown_keys({"transport", "link", "components"});

  HostSpec host;
  host.name = name;
  host.transport = h.get_enum("transport", file.transport, known_transports());
  if (host.transport == kLossyTransport) {
    host.link = parse_link(h, file.link);
    try {
      runtime::host_block(name);
    } catch (const std::invalid_argument&) {
      hosts.fail(name, std::string("a host named ") + lossy_host_names() + " (lossy-udp tells the two ends of the "
                       "radio link apart by host name)", single_quoted(name));
    }
  } else if (h.has("link")) {
    h.fail("link", std::string("no link on a host whose transport is not ") + kLossyTransport +
                       " (the link emulation runs in that transport)",
           single_quoted(h.get_string("link", "")) + " with transport " + host.transport);
  }
  const Node comps = h.child("components");
  if (!comps.is_sequence() || comps.size() == 0) {
    h.fail("components", "a non-empty list of components", kind_of(comps));
  }
  for (std::size_t i = 0; i < comps.size(); ++i) host.components.push_back(parse_component(comps.at(i), ctx));
  return host;
}

}  // namespace

std::string_view to_string(RestartPolicy policy) { return kPolicyNames[static_cast<int>(policy)]; }

const std::vector<std::string>& known_transports() {
  static const std::vector<std::string> names{"shm", "udp", "tcp", kLossyTransport};
  return names;
}

std::string lossy_host_names() {
  std::string out;
  for (const auto& b : runtime::host_blocks()) {
    if (!b.name.empty()) out += (out.empty() ? "" : "|") + b.name;
  }
  return out;
}

std::vector<std::string> available_components(const fs::path& bin_dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (fs::directory_iterator it(bin_dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string file = it->path().filename().string();
    if (file.size() > 4 && file.rfind("mav_", 0) == 0 && is_executable_file(it->path())) {
      out.push_back(file.substr(4));
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

DeployFile parse_deploy(const Node& root, const DeployPaths& paths) {
  root.reject_unknown_keys({"domain", "transport", "link", "qos", "vehicle", "security", "hosts"});
  DeployFile d;
  d.file = root.file();
  ComponentContext ctx{paths, fs::absolute(paths.root).lexically_normal(), {}};

  d.domain = static_cast<int>(root.get_int("domain", d.domain, {0, 230}));
  d.transport = root.get_enum("transport", d.transport, known_transports());
  d.link = parse_link(root, "");
  if (const std::string qos = root.get_string("qos", ""); !qos.empty()) {
    d.qos = require_existing_file(root, "qos", qos, ctx.root);
  }
  d.vehicle = root.get_string("vehicle", d.vehicle);
  if (!is_topic_segment(d.vehicle)) {
    root.fail("vehicle", "a vehicle id of letters, digits and '_', not starting with a digit", single_quoted(d.vehicle));
  }

  if (!root.has("hosts")) root.fail("hosts", "a mapping of host names to their components (required key is missing)");
  const Node hosts = root.child("hosts");
  if (!hosts.is_map() || hosts.size() == 0) {
    root.fail("hosts", "a non-empty mapping of host names to their components", kind_of(hosts));
  }
  for (const auto& name : hosts.keys()) d.hosts.push_back(parse_host(hosts, name, d, ctx));
  if (const std::string security = root.get_string("security", ""); !security.empty()) {
    d.security = require_security_dir(root, security, ctx.root, d.hosts);
  }
  const bool any_lossy = std::any_of(d.hosts.begin(), d.hosts.end(), [](const HostSpec& h) {
    return h.transport == kLossyTransport;
  });
  if (!d.link.empty() && !any_lossy) {
    root.fail("link", std::string("a link only with some host on transport: ") + kLossyTransport +
                          " (the link emulation runs in that transport)",
              single_quoted(d.link) + " with no " + kLossyTransport + " host");
  }
  return d;
}

DeployFile load_deploy_file(const fs::path& path, const DeployPaths& paths, const std::string& display_name) {
  const std::string name = display_name.empty() ? path.string() : display_name;
  std::ifstream in(path);
  if (!in) throw ConfigError(name, "", "a readable YAML deploy file", "cannot open it");
  std::stringstream text;
  text << in.rdbuf();
  return parse_deploy(Node::from_string(text.str(), name), paths);
}

}  // namespace mav::launch
