#include "sensors_options.hpp"

#include <filesystem>

namespace mav::sensors {

SensorsOptions SensorsOptions::from_config(const config::Node& node, const std::string& source_dir) {
  SensorsOptions o;
  if (node.is_null()) return o;
  node.reject_unknown_keys(
      {"backend", "dataset", "reader", "player", "stamp", "camera_frame_id", "imu_frame_id", "progress_period_s",
                          "wait_for_subscribers", "wait_timeout_s", "world", "sim", "jpeg_quality", "video_fec", "fec",
                          "down_camera_frame_id", "range_frame_id", "camera"});
  o.backend = node.get_enum("backend", o.backend, {"euroc", "sim", "camera"});
  o.dataset_dir = node.get_string("dataset", "");
  if (!o.dataset_dir.empty() && std::filesystem::path(o.dataset_dir).is_relative()) {
    o.dataset_dir = (std::filesystem::path(source_dir) / o.dataset_dir).lexically_normal().string();
  }
  const config::Node reader = node.child("reader", false);
  if (!reader.is_null()) {
    reader.reject_unknown_keys({"camera", "require_imu", "check_images_exist", "load_ground_truth"});
    o.reader = EurocReaderOptions::from_config(reader);
  }
  const config::Node player = node.child("player", false);
  if (!player.is_null()) {
    player.reject_unknown_keys({"rate", "loop", "max_loops", "play_frames", "play_imu", "max_sleep_chunk_ms"});
    o.player = PlayerOptions::from_config(player);
  }
  o.stamp = node.get_enum("stamp", o.stamp, {"wall", "recorded"});
  o.camera_frame_id = node.get_string("camera_frame_id", o.camera_frame_id);
  o.imu_frame_id = node.get_string("imu_frame_id", o.imu_frame_id);
  o.progress_period_s = node.get_double("progress_period_s", o.progress_period_s, {0.1, 3600.0});
  o.wait_for_subscribers = static_cast<int>(node.get_int("wait_for_subscribers", o.wait_for_subscribers, {0, 100}));
  o.wait_timeout_s = node.get_double("wait_timeout_s", o.wait_timeout_s, {0.0, 3600.0});
  o.world_file = node.get_string("world", "");
  if (!o.world_file.empty()) {
    if (std::filesystem::path(o.world_file).is_relative()) {
      o.world_file = (std::filesystem::path(source_dir) / o.world_file).lexically_normal().string();
    }
    o.world = world::ForestOptions::from_config(config::Node::load_file(o.world_file));
  }
  if (o.backend == "sim" && o.world_file.empty()) node.fail("world", "the world config file the simulator uses");
  o.sim = SimSensorsOptions::from_config(node.child("sim", false));
  o.jpeg_quality = static_cast<int>(node.get_int("jpeg_quality", o.jpeg_quality, {0, 100}));
  o.video_fec = node.get_bool("video_fec", o.video_fec);
  if (node.has("fec")) o.fec = link_fec::FecOptions::from_config(node.child("fec"));
  o.camera = LiveCameraOptions::from_config(node.child("camera", false));
  o.down_camera_frame_id = node.get_string("down_camera_frame_id", o.down_camera_frame_id);
  o.range_frame_id = node.get_string("range_frame_id", o.range_frame_id);
  return o;
}

}  // namespace mav::sensors
