#pragma once
// `mav record [--topics PATTERN...] --out FILE.mcap`: topics of the domain into an MCAP file.
#include <string>
#include <vector>

#include "tool_participant.hpp"

namespace CLI {
class App;
}

namespace mav::tools {

struct RecordFlags {
  DdsFlags dds;
  std::vector<std::string> topics;  // fnmatch patterns on the ROS 2 or DDS name; empty = all
  std::string out;
  double duration_s = 0.0;  // 0 = until SIGINT/SIGTERM
  double wait_s = 2.0;      // discovery before the patterns are checked (0: no check)
  std::string compression = "zstd";
  bool json = false;
};

/// Exit status: 0 recorded, 2 a pattern matched no topic (nothing written).
int run_record(const RecordFlags& flags);
void register_record_command(CLI::App& app);

}  // namespace mav::tools
