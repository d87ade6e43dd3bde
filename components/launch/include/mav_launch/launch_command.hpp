#pragma once
// `mav launch deploy/<file>.yaml [--host NAME]... [--domain N] [--transport shm|udp|tcp|lossy-udp]
//  [--link loss=10,delay_ms=20,...|off] [--vehicle ID] [--duration S] [--grace S] [--dry-run]`
//
// The one way to start a deployment, so the arguments every component gets are built in one
// place. Exit status: 0 clean, 1 a component failed or had to be killed, 2 the deploy file or
// the command line is wrong (one line on stderr: "<file>: key '<key>': expected ...").
#include "mav_launch/launch_plan.hpp"

#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace mav::launch {

/// Where the launcher runs from; computed by the caller (the `mav` tool knows its own path).
struct LaunchEnvironment {
  std::filesystem::path root;     ///< repo root: base of relative paths in deploy files
  std::filesystem::path bin_dir;  ///< holds the mav_<component> executables
};

struct LaunchRequest {
  LaunchEnvironment env;
  /// The deploy file as typed: relative to the working directory, or else to `env.root`.
  std::string deploy_file;
  std::vector<std::string> hosts;  ///< hosts to run; empty runs every host of the file
  LaunchOverrides overrides;
  std::optional<double> duration_s;  ///< stop after this long
  double grace_s = 5.0;              ///< SIGTERM-to-SIGKILL grace period on stop
  bool dry_run = false;              ///< print the command lines instead of running them
  bool handle_signals = true;        ///< SIGINT/SIGTERM stop the launch (off in tests)
};

/// Runs the request; supervisor lines go straight to stdout, the error line to stderr.
int run_launch(const LaunchRequest& request);

/// As above with the output in `out` (dry-run lines and supervisor lines) and `err`, for tests.
int run_launch(const LaunchRequest& request, std::ostream& out, std::ostream& err);

/// Adds the `launch` subcommand to `app`. Its callback runs run_launch() and, for a non-zero
/// status, throws CLI::RuntimeError(status), which the usual `catch (const CLI::ParseError& e)
/// { return app.exit(e); }` (or CLI11_PARSE) turns into the process exit status silently.
void register_launch_command(CLI::App& app, LaunchEnvironment env);

}  // namespace mav::launch
