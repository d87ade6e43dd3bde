#pragma once
// One child process the supervisor runs: what to exec and how to treat its exits.
//
// Kept apart from the deploy file so the supervisor knows nothing about YAML, hosts or DDS
// arguments, and tests can supervise any program.
#include "mav_launch/deploy_file.hpp"

#include <string>
#include <utility>
#include <vector>

namespace mav::launch {

struct ProcessSpec {
  std::string name;               ///< log prefix: every output line reads "[name] line"
  std::vector<std::string> argv;  ///< argv[0] is the absolute path of the executable
  std::vector<std::pair<std::string, std::string>> env;  ///< set on top of the launcher's environment
  RestartSpec restart;
  std::string host;               ///< the deploy file's host it belongs to ("" outside a deploy file)
};

}  // namespace mav::launch
