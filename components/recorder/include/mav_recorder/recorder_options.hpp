#pragma once
// What the recorder component records and how (the config of mav_recorder; `mav record` fills
// the same struct from its flags).
#include <string>
#include <vector>

#include "mav_config/config.hpp"

namespace mav::recorder {

struct RecorderOptions {
  /// The MCAP file; written in place as it records (a killed recorder leaves a file readable
  /// up to its last closed chunk), so no temporary name.
  std::string out_path;
  /// Shell patterns (fnmatch) on the ROS 2 (/mav1/imu) or DDS (rt/mav1/imu) name; empty = all.
  std::vector<std::string> topics;
  /// Chunk compression: zstd | lz4 | none.
  std::string compression = "zstd";
  /// Seconds between closing the current chunk: the most a SIGKILL can lose. (0.1, 60].
  double flush_period_s = 1.0;
  /// Bytes waiting for the writer thread before samples are dropped (counted), MiB. [1, 16384].
  double max_queue_mib = 512.0;

  /// Throws config::ConfigError naming the key and the allowed range.
  void validate() const;
  /// Keys out, topics, compression, flush_period_s, max_queue_mib; unknown keys refused.
  static RecorderOptions from_config(const config::Node& node);
};

}  // namespace mav::recorder
