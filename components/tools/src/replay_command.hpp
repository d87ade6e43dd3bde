#pragma once
// `mav replay FILE.mcap [--rate R] [--topics ...] [--loop]`: a recording back onto DDS.
#include <string>
#include <vector>

#include "tool_participant.hpp"

namespace CLI {
class App;
}

namespace mav::tools {

struct ReplayFlags {
  DdsFlags dds;
  std::string file;
  double rate = 1.0;
  std::vector<std::string> topics;  // fnmatch patterns on the ROS 2 or DDS name; empty = all
  bool loop = false;
  double wait_s = 1.0;  // for subscribers to match before the first message
  bool json = false;
};

/// Exit status: 0 replayed, 1 the file is damaged (replayed up to the damage, reported),
/// 2 a pattern matched no recorded topic.
int run_replay(const ReplayFlags& flags);
void register_replay_command(CLI::App& app);

}  // namespace mav::tools
