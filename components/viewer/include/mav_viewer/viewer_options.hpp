#pragma once
// Options of the viewer component (config/viewer/viewer.yaml). Every key is optional.
#include <string>

#include "mav_config/config.hpp"
#include "mav_sensors/depth_colormap.hpp"
#include "mav_viewer/top_down_map.hpp"

namespace mav::viewer {

struct ViewerOptions {
  /// Address both servers listen on. Loopback by default: the view is for this machine unless
  /// the operator opens it on purpose (e.g. the base station's LAN address). An IPv4/IPv6 literal.
  std::string bind_address = "127.0.0.1";
  /// Foxglove WebSocket port (Foxglove's default 8765); 0: any free port (logged). -1: off.
  int websocket_port = 8765;
  /// Live page port; 0: any free port (logged); -1: off.
  int http_port = 8080;
  /// Encoding rate, Hz: at most this often is the newest sample of each stream encoded and sent
  /// (base64, jet + PNG, the map), so a 200 Hz stream costs the viewer 15 encodings a second;
  /// also the page's poll rate. (0, 60].
  double page_rate_hz = 15.0;
  /// A Foxglove client with more than this many bytes not yet written to its socket gets no new
  /// data frame until it drains (the frame is dropped and counted), KiB. [64, 1048576].
  double max_client_buffer_kib = 4096.0;
  /// Encoding for the page stops this long after its last request (nobody watching), s. [0.5, 3600].
  double page_idle_s = 3.0;
  /// Key `library`: the planner's trajectory library file (the planner's own `library` key),
  /// drawn at the chosen trajectory's start; relative to the source tree; "" = chosen only.
  std::string library_file = "config/planner/library.txt";
  /// Reader QoS profile of every subscription: the default "video" is best effort, volatile,
  /// depth 1: it matches every writer and never acknowledges, so a slow viewer never holds back
  /// a writer of the pipeline (newest-only is all a view needs).
  std::string qos_profile = "video";
  /// zlib level of the depth and map PNGs, [0, 9].
  int png_compression = 1;
  /// Depth range of the inverted jet.
  sensors::DepthColormapOptions depth_colours;
  /// The page's top-down map.
  MapViewOptions map;
  /// A stream silent this long shows rate 0 (its last rate would otherwise stay up), s. [0.5, 600].
  double stale_after_s = 2.0;

  /// Throws config::ConfigError naming the key and its allowed range.
  void validate() const;
  /// Keys as the fields but `library` (depth_colours: {near_m, far_m}; map: MapViewOptions); unknown keys are
  /// refused; a relative library_file is resolved against `source_dir`.
  static ViewerOptions from_config(const config::Node& node, const std::string& source_dir);
};

}  // namespace mav::viewer
