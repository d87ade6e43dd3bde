#pragma once
// The viewer's state between DDS and the two servers: the newest sample of every stream (DDS
// callbacks only store it), the Foxglove session, and the encoder tick that turns the newest
// samples into Foxglove messages and the live page's images, at most at the page rate and only
// for what someone is watching. Thread-safe: DDS threads call on_*, the WebSocket I/O thread
// calls on_ws_*, the HTTP threads call http_get, the node's encoder thread calls tick().
#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "mav_controlPubSubTypes.h"
#include "mav_mappingPubSubTypes.h"
#include "mav_monitor/health_table.hpp"
#include "mav_perceptionPubSubTypes.h"
#include "mav_planner/library.hpp"
#include "mav_planningPubSubTypes.h"
#include "mav_runtime/rate_meter.hpp"
#include "mav_simPubSubTypes.h"
#include "mav_statePubSubTypes.h"
#include "mav_viewer/foxglove_messages.hpp"
#include "mav_viewer/foxglove_session.hpp"
#include "mav_viewer/live_page.hpp"
#include "mav_viewer/newest_per_key.hpp"
#include "mav_viewer/top_down_map.hpp"
#include "mav_viewer/viewer_options.hpp"
#include "sensor_msgsPubSubTypes.h"

namespace mav::viewer {

/// The pipeline stages whose outputs the viewer receives (and whose rates the page shows).
enum class Stage { kCamera, kVoPose, kDepth, kState, kObstacles, kTrajectory, kWind, kTruth, kCount };

/// A sample as it arrived: shared so the encoder reads it without copying 2.4 MB depth maps.
template <class T>
struct Arrival {
  std::shared_ptr<const T> msg;
  std::int64_t receive_t_ns = 0;  ///< the viewer's clock (simulated time under --use-sim-time)
};

struct HttpReply {
  int status = 200;
  std::string content_type = "text/plain";
  std::string body;
};

class LiveView {
 public:
  /// Sends one WebSocket message: (client, payload, binary, droppable). Set before tick() runs.
  using WsSend = std::function<void(foxglove::ClientId, std::string, bool, bool)>;

  /// `library` may be empty (drawn: the chosen trajectory only). `topics_for` gives each stage's
  /// ROS 2 topic name for the rates table.
  LiveView(const ViewerOptions& options, std::string vehicle_id, planner::TrajectoryLibrary library,
           std::function<std::string(Stage)> topic_of, WsSend ws_send);

  // DDS callbacks (any thread): store the newest sample, count the arrival.
  void on_camera(const sensor_msgs::msg::CompressedImage& m, std::int64_t clock_ns);
  void on_depth(const msg::DepthMap& m, std::int64_t clock_ns);
  void on_vo_pose(const msg::VoPose& m, std::int64_t clock_ns);
  void on_state(const msg::VehicleState& m, std::int64_t clock_ns);
  void on_truth(const msg::GroundTruth& m, std::int64_t clock_ns);
  void on_trajectory(const msg::Trajectory& m, std::int64_t clock_ns);
  void on_obstacles(const msg::ObstacleMap& m, std::int64_t clock_ns);
  void on_wind(const msg::WindEstimate& m, std::int64_t clock_ns);
  void on_heartbeat(const monitor::HeartbeatSample& hb);

  // WebSocket events (the server's I/O thread).
  void on_ws_open(foxglove::ClientId client);
  void on_ws_close(foxglove::ClientId client);
  void on_ws_message(foxglove::ClientId client, const std::string& payload, bool binary);

  /// GET path?query (HTTP threads). /live.json?camera=S&depth=S&map=S also carries, base64,
  /// every image newer than the sequence number the page shows, so an update is one request.
  HttpReply http_get(const std::string& path, const std::map<std::string, std::string>& query);

  /// One encoder step: advertise channels that got their first sample, encode and send what is
  /// new and watched, grow the flown paths, redraw the page's images. `clock_ns`: the viewer's
  /// clock for the Foxglove receive stamps.
  void tick(std::int64_t clock_ns);

  /// Tells the page where Foxglove connects ("" = not served).
  void set_foxglove_url(std::string url);
  void set_ws_stats(std::uint64_t clients, std::uint64_t dropped);

  struct Stats {
    std::uint64_t page_frames = 0;      ///< page frames produced
    double page_rate_hz = 0.0;          ///< new camera frames fetched by the page per second
    std::uint64_t ws_messages = 0;      ///< Foxglove message frames handed to the server
    std::uint64_t encode_errors = 0;
  };
  Stats stats() const;

 private:
  struct ChannelState {
    std::uint32_t id = 0;
    std::uint64_t sent_seq = 0;
    std::uint64_t sent_generation = 0;
  };
  struct StageMeter {
    runtime::RateMeter meter{64};
    std::uint64_t count = 0;
    std::int64_t last_ns = -1;  // steady clock
  };
  enum Ch {
    kChCamera, kChDepth, kChVoPose, kChState, kChTruth, kChTrajectory, kChLibrary, kChObstMean, kChObstNear,
    kChObstFar, kChWind, kChRates, kChCount
  };

  void arrived(Stage stage);
  bool ws_due(Ch ch, std::uint64_t seq);
  void ws_publish(Ch ch, std::uint64_t seq, std::int64_t receive_t_ns, const std::string& payload);
  void send_all(const std::vector<foxglove::TextOut>& texts);
  std::vector<foxglove::StageRate> stage_rates(std::int64_t steady_ns);
  std::vector<foxglove::ComponentView> components(std::int64_t steady_ns);
  bool page_active(std::int64_t steady_ns) const;
  MapScene map_scene();
  void encode_ws(std::int64_t clock_ns);
  void encode_page(std::int64_t steady_ns);

  ViewerOptions options_;
  std::string vehicle_id_;
  planner::TrajectoryLibrary library_;
  std::function<std::string(Stage)> topic_of_;
  WsSend ws_send_;
  std::string page_html_;

  LatestSample<Arrival<sensor_msgs::msg::CompressedImage>> camera_;
  LatestSample<Arrival<msg::DepthMap>> depth_;
  LatestSample<Arrival<msg::VoPose>> vo_pose_;
  LatestSample<Arrival<msg::VehicleState>> state_;
  LatestSample<Arrival<msg::GroundTruth>> truth_;
  LatestSample<Arrival<msg::Trajectory>> trajectory_;
  LatestSample<Arrival<msg::ObstacleMap>> obstacles_;
  LatestSample<Arrival<msg::WindEstimate>> wind_;

  mutable std::mutex rates_mutex_;
  std::vector<StageMeter> meters_;
  monitor::HealthTable health_;

  mutable std::mutex session_mutex_;
  foxglove::FoxgloveSession session_;
  std::vector<ChannelState> channels_;

  // Encoder-thread state.
  FlightPath path_estimated_;
  FlightPath path_truth_;
  std::uint64_t path_state_seq_ = 0, path_truth_seq_ = 0;
  std::uint64_t page_camera_seq_ = 0, page_depth_seq_ = 0, map_inputs_seq_ = 0;
  std::int64_t last_rates_ns_ = 0;

  // Page state (HTTP threads read it).
  mutable std::mutex page_mutex_;
  std::shared_ptr<const std::string> camera_bytes_, depth_png_, map_png_;
  std::string camera_type_ = "image/jpeg";
  LiveStatus status_;
  std::vector<foxglove::StageRate> page_stages_;
  std::vector<foxglove::ComponentView> page_components_;
  std::string foxglove_url_;
  std::uint64_t last_served_camera_seq_ = 0;
  runtime::RateMeter page_meter_{32};
  std::int64_t last_page_frame_ns_ = -1;
  std::atomic<std::int64_t> last_request_ns_{-1};
  std::atomic<std::uint64_t> ws_messages_{0};
  std::atomic<std::uint64_t> encode_errors_{0};
};

/// Steady-clock nanoseconds (the page's idleness and the stage rates are measured on it).
std::int64_t steady_now_ns();

}  // namespace mav::viewer
