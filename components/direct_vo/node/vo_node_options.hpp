#pragma once
// The direct_vo node's options (config/direct_vo/*.yaml): the VO's own options (key `vo:`; the
// camera intrinsics and distortion are replaced by the front camera's CameraInfo, the mount
// T_body_cam stays from config), which image stream to read and how often to publish depth.
#include <string>

#include "mav_config/config.hpp"
#include "mav_direct_vo/direct_vo.hpp"

namespace mav::direct_vo {

struct VoNodeOptions {
  DirectVoOptions vo;
  /// "compressed": the JPEG stream of the wireless video link (the base station's view);
  /// "compressed_fec": the same frames as erasure-coded shards (a lossy radio; the sensors'
  /// video_fec); "raw": the uncompressed image (same host, or a wired link).
  std::string input = "compressed";
  /// The keyframe's depth map (with its variance: the mapper's three hypotheses) is published at
  /// most this often and on every new keyframe, Hz.
  double depth_rate_hz = 15.0;
  /// A frame waits at most this long for the gyro and the vehicle state to reach its stamp
  /// (they come on other topics, from the vehicle), ms; then it runs with what has arrived.
  int input_wait_ms = 100;
  /// Keys vo, input, depth_rate_hz, input_wait_ms; unknown keys refused. (No backlog option: a frame that
  /// arrives while the VO is busy replaces the waiting one, so the VO always runs on the newest.)
  static VoNodeOptions from_config(const config::Node& node);
};

}  // namespace mav::direct_vo
