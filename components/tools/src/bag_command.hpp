#pragma once
// `mav record`, `mav replay` and `mav bag info`: flights as MCAP files (https://mcap.dev/spec)
// that Foxglove and `ros2 bag` open, and back onto DDS at their original timing.
namespace CLI {
class App;
}

namespace mav::tools {

void register_bag_commands(CLI::App& app);

}  // namespace mav::tools
