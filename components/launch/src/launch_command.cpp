#include "mav_launch/launch_command.hpp"

#include "mav_config/config.hpp"
#include "mav_launch/supervisor.hpp"

#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>
#include <sstream>

namespace mav::launch {

namespace fs = std::filesystem;

namespace {

constexpr int kUsageError = 2;

/// The deploy file as typed if it exists from here, else the same path below the repo root,
/// so `mav launch deploy/x.yaml` works from any directory.
fs::path locate_deploy_file(const std::string& typed, const fs::path& root) {
  const fs::path p(typed);
  std::error_code ec;
  if (p.is_absolute() || fs::exists(p, ec) || !fs::exists(root / p, ec)) return p;
  return root / p;
}

std::string format_seconds(double s) {
  std::ostringstream out;
  out << s;
  return out.str();
}

void validate_request(const LaunchRequest& r) {
  if (r.duration_s && !(*r.duration_s > 0)) {
    throw config::ConfigError("command line", "--duration", "a number of seconds > 0", format_seconds(*r.duration_s));
  }
  if (!(r.grace_s >= 0)) {
    throw config::ConfigError("command line", "--grace", "a number of seconds >= 0", format_seconds(r.grace_s));
  }
}

int launch(const LaunchRequest& r, std::ostream& out, std::ostream& err, Supervisor::LineSink sink) {
  std::vector<ProcessSpec> processes;
  try {
    validate_request(r);
    const DeployPaths paths{r.env.root, r.env.bin_dir};
    const DeployFile deploy = load_deploy_file(locate_deploy_file(r.deploy_file, r.env.root), paths, r.deploy_file);
    processes = plan_launch(deploy, r.hosts, r.overrides);
  } catch (const config::ConfigError& e) {
    err << e.what() << std::endl;
    return kUsageError;
  }

  if (r.dry_run) {
    for (const auto& p : processes) out << command_line(p) << '\n';
    out.flush();
    return 0;
  }
  try {
    SupervisorOptions options;
    options.grace_s = r.grace_s;
    options.duration_s = r.duration_s;
    options.handle_signals = r.handle_signals;
    Supervisor supervisor(std::move(processes), options, std::move(sink));
    return supervisor.run();
  } catch (const std::exception& e) {
    err << "[launch] " << e.what() << std::endl;
    return 1;
  }
}

}  // namespace

int run_launch(const LaunchRequest& request) {
  return launch(request, std::cout, std::cerr, {});  // default sink: whole-line writes to fd 1
}

int run_launch(const LaunchRequest& request, std::ostream& out, std::ostream& err) {
  return launch(request, out, err, [&out](std::string_view line) { out << line << '\n' << std::flush; });
}

void register_launch_command(CLI::App& app, LaunchEnvironment env) {
  CLI::App* cmd = app.add_subcommand("launch", "Start the components of a deploy file and supervise them");
  auto request = std::make_shared<LaunchRequest>();
  auto domain = std::make_shared<int>(0);
  auto transport = std::make_shared<std::string>();
  auto vehicle = std::make_shared<std::string>();
  auto link = std::make_shared<std::string>();
  auto duration = std::make_shared<double>(0.0);
  request->env = std::move(env);

  cmd->add_option("deploy_file", request->deploy_file, "Deploy file, e.g. deploy/all_in_one.yaml")->required();
  cmd->add_option("--host", request->hosts, "Run only this host of the file (repeatable; default: all)");
  CLI::Option* domain_opt = cmd->add_option("--domain", *domain, "DDS domain [0, 230], instead of the file's");
  CLI::Option* transport_opt =
      cmd->add_option("--transport", *transport, "shm|udp|tcp|lossy-udp, instead of the file's");
  CLI::Option* link_opt = cmd->add_option(
      "--link", *link,
      "Emulate the vehicle-base station radio link on every host (lossy-udp), e.g. "
      "loss=10,delay_ms=20,jitter_ms=5,rate_mbps=10,burst=3; 'off' for none");
  CLI::Option* vehicle_opt = cmd->add_option("--vehicle", *vehicle, "Vehicle id, instead of the file's");
  CLI::Option* duration_opt = cmd->add_option("--duration", *duration, "Stop by itself after S seconds");
  cmd->add_option("--grace", request->grace_s, "Seconds between SIGTERM and SIGKILL on stop (default 5)");
  cmd->add_flag("--dry-run", request->dry_run, "Print the command lines and exit");

  cmd->callback([=] {
    LaunchRequest r = *request;
    if (domain_opt->count() > 0) r.overrides.domain = *domain;
    if (transport_opt->count() > 0) r.overrides.transport = *transport;
    if (vehicle_opt->count() > 0) r.overrides.vehicle = *vehicle;
    if (link_opt->count() > 0) r.overrides.link = *link;
    if (duration_opt->count() > 0) r.duration_s = *duration;
    const int status = run_launch(r);
    if (status != 0) throw CLI::RuntimeError(status);
  });
}

}  // namespace mav::launch
