// `mav`: the project's command-line tool (launch, topic introspection, benchmarks, datasets).
#include <CLI/CLI.hpp>

#include <iostream>

#include "bag_command.hpp"
#include "bench_command.hpp"
#include "dataset_command.hpp"
#include "controller_commands.hpp"
#include "eval_command.hpp"
#include "mav_config/config.hpp"
#include "mav_launch/launch_command.hpp"
#include "mav_runtime/paths.hpp"
#include "planner_command.hpp"
#include "security_command.hpp"
#include "topic_command.hpp"

int main(int argc, char** argv) {
  CLI::App app("mav: monocular forest flight system (Daftry et al.) on DDS", "mav");
  app.require_subcommand(1);
  app.set_version_flag("--version", "mav 0.1.0");
  mav::launch::register_launch_command(
      app, mav::launch::LaunchEnvironment{mav::runtime::source_dir(), mav::runtime::executable_dir()});
  mav::tools::register_topic_command(app);
  mav::tools::register_bench_command(app);
  mav::tools::register_dataset_command(app);
  mav::tools::register_eval_command(app);
  mav::tools::register_sysid_command(app);
  mav::tools::register_mission_command(app);
  mav::tools::register_fly_command(app);
  mav::tools::register_planner_command(app);
  mav::tools::register_security_command(app);
  mav::tools::register_bag_commands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::Error& e) {
    return app.exit(e) == 0 ? 0 : (dynamic_cast<const CLI::RuntimeError*>(&e) ? e.get_exit_code() : 2);
  } catch (const mav::config::ConfigError& e) {
    std::cerr << e.what() << std::endl;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "mav: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
