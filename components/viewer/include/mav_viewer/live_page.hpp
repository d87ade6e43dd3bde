#pragma once
// The live page for a user with nothing installed: one self-contained HTML + JS file served
// from memory by the viewer's HTTP server. It polls /live.json, telling the sequence numbers
// of the images it shows; the answer carries the status and every newer image (base64), so an
// update costs one round trip and one request is in flight at a time: a slow browser skips
// frames instead of queueing them. It shows the camera, the depth, the map, the stage rates
// and component health.
//
//   GET /            this page
//   GET /live.json?camera=S&depth=S&map=S
//                    {"frame","camera_seq","depth_seq","map_seq","page_rate_hz","stages","components",
//                     "images":{"camera":{"seq","type","data"},...}}
//   GET /camera.jpg  newest front-camera JPEG (as the vehicle sent it)
//   GET /depth.png   newest depth map, inverted jet
//   GET /map.png     newest top-down map
#include <cstdint>
#include <span>
#include <string>

#include "mav_viewer/foxglove_messages.hpp"

namespace mav::viewer {

/// Where the page puts things (CSS px of a 1280 x 900 page): tests look at these regions of a
/// screenshot taken at that window size.
struct PageLayout {
  static constexpr int kWidth = 1280;
  static constexpr int kHeight = 900;
  static constexpr int kCameraLeft = 0, kCameraTop = 40, kCameraWidth = 640, kCameraHeight = 480;
  static constexpr int kDepthLeft = 640, kDepthTop = 40, kDepthWidth = 640, kDepthHeight = 480;
  static constexpr int kMapLeft = 0, kMapTop = 530, kMapSize = 360;
};

struct LivePageInfo {
  std::string vehicle_id = "mav1";
  double poll_rate_hz = 30.0;    ///< how often the page asks /live.json for news
  std::string foxglove_url;      ///< shown to the user ("" when the WebSocket server is off)
};

/// The page's HTML (with its script inline).
std::string live_page_html(const LivePageInfo& info);

/// What /live.json says at one moment.
struct LiveStatus {
  std::uint64_t frame = 0;       ///< page frames produced: +1 whenever any of the images changed
  std::uint64_t camera_seq = 0;  ///< 0: none yet
  std::uint64_t depth_seq = 0;
  std::uint64_t map_seq = 0;
  double page_rate_hz = 0.0;     ///< new camera frames the page(s) fetched per second
  std::uint64_t ws_clients = 0;
  std::uint64_t ws_dropped = 0;  ///< Foxglove frames not sent to a client whose socket was full
  std::int64_t t_ns = 0;
};
/// An image /live.json carries to the page (the bytes are base64 in the JSON).
struct PageImage {
  std::string name;          ///< "camera", "depth", "map": the page element it goes to
  std::uint64_t seq = 0;
  std::string content_type;  ///< "image/jpeg", "image/png"
  const std::string* bytes = nullptr;
};
/// {"frame",...,"stages","components","images":{"camera":{"seq","type","data"},...}}
std::string live_status_json(const LiveStatus& status, std::span<const foxglove::StageRate> stages,
                             std::span<const foxglove::ComponentView> components,
                             std::span<const PageImage> images = {});

}  // namespace mav::viewer
