#pragma once
// Options of the sensors component (one struct, defaults here, validated on load).
#include <string>

#include "mav_link_fec/frame_fec.hpp"

#include "mav_config/config.hpp"
#include "mav_sensors/euroc_dataset.hpp"
#include "mav_sensors/euroc_player.hpp"
#include "mav_sensors/live_camera.hpp"
#include "mav_sensors/sim_sensor_suite.hpp"
#include "mav_world/forest_options.hpp"

namespace mav::sensors {

struct SensorsOptions {
  std::string backend = "euroc";          // euroc: dataset playback; sim: sensor models on the simulator's
                                          // truth; camera: a live camera (OpenCV VideoCapture)
  std::string dataset_dir;                // euroc: root holding mav0/; relative paths from the repo root
  EurocReaderOptions reader;              // key `reader:`
  PlayerOptions player;                   // key `player:` (rate, loop, ...)
  std::string stamp = "wall";             // wall: stamp at publication time (as a live driver does);
                                          // recorded: the dataset's own timestamps
  std::string camera_frame_id = "cam_front";
  std::string imu_frame_id = "imu";
  double progress_period_s = 5.0;         // how often playback progress is logged
  int wait_for_subscribers = 0;           // start playback once this many readers of the front
                                          // camera matched (0: at once), like a bag player's wait
  double wait_timeout_s = 30.0;           // then start anyway, with a warning

  // camera backend: key `camera:`
  LiveCameraOptions camera;

  // sim backend
  std::string world_file;                 // the same world config the simulator loads
  world::ForestOptions world;
  SimSensorsOptions sim;                  // key `sim:` (cameras, IMU, range)
  int jpeg_quality = 80;                  // front camera also as JPEG for the video link; 0: off
  bool video_fec = true;                  // the JPEG frames also as erasure-coded shards (video_publisher.hpp)
  link_fec::FecOptions fec;               // key `fec:` (parity_ratio, shard_payload_bytes, ...)
  std::string down_camera_frame_id = "cam_down";
  std::string range_frame_id = "range";

  /// Reads the component's YAML; `source_dir` resolves a relative dataset path.
  static SensorsOptions from_config(const config::Node& node, const std::string& source_dir);
};

}  // namespace mav::sensors
