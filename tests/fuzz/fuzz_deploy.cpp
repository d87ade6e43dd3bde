// Harness: deploy files (deploy/*.yaml) through the launcher's parser, then through the launch
// plan `mav launch` makes of an accepted one (every host, no overrides) and its command lines.
// parse_deploy must return or throw ConfigError naming the key; plan_launch of what it accepted
// must not throw at all (the file was validated), and a command line is never empty.
//
// Paths: relative config/qos/security paths resolve against the repository (the committed
// configs exist there); the component executables are empty stand-ins in a scratch bin folder,
// so the result does not depend on what was built.
#include <sys/stat.h>

#include <filesystem>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "mav_config/config.hpp"
#include "mav_launch/deploy_file.hpp"
#include "mav_launch/launch_plan.hpp"

namespace {

const mav::launch::DeployPaths& paths() {
  static const mav::launch::DeployPaths p = [] {
    const std::filesystem::path bin = mav::fuzz::scratch_dir() / "bin";
    std::filesystem::create_directories(bin);
    for (const char* c : {"sim", "sensors", "state_estimator", "controller", "direct_vo", "mapper", "planner",
                          "monitor", "recorder"}) {
      const std::string exe = (bin / (std::string("mav_") + c)).string();
      mav::fuzz::write_scratch_file("bin/mav_" + std::string(c), "#!/bin/sh\n");
      ::chmod(exe.c_str(), 0755);
    }
    return mav::launch::DeployPaths{mav::fuzz::source_dir(), bin};
  }();
  return p;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  mav::launch::DeployFile deploy;
  try {
    deploy = mav::launch::parse_deploy(mav::config::Node::from_string(text, "fuzz_deploy.yaml"), paths());
  } catch (const mav::config::ConfigError&) {
    return 0;
  }
  std::vector<std::string> hosts;
  for (const auto& h : deploy.hosts) hosts.push_back(h.name);
  for (const auto& process : mav::launch::plan_launch(deploy, hosts, {})) {
    if (mav::launch::command_line(process).empty()) mav::fuzz::finding("empty command line");
  }
  return 0;
}
