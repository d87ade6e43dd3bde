// mav_viewer: the live view of a flight on the base station (issue 10). Subscribes to the
// camera, the estimated depth, the poses, the chosen trajectory, the obstacle maps, the wind
// estimate and the heartbeats; serves them to Foxglove over the Foxglove WebSocket protocol and
// to any browser as a small live page. Never slows the pipeline: best-effort depth-1 readers
// that only store the newest sample, encoding on a thread of its own at the page rate and only
// for what is watched, and a client whose socket is full skips frames.
#include <CLI/CLI.hpp>

#include <condition_variable>
#include <filesystem>
#include <memory>
#include <optional>
#include <thread>

#include "live_view.hpp"
#include "mav_files/atomic_file.hpp"
#include "mav_msgconv/depth_map_conversions.hpp"
#include "mav_planner/library_io.hpp"
#include "mav_runtime/component.hpp"
#include "mav_runtime/paths.hpp"
#include "mav_runtime/pubsub.hpp"
#include "mav_systemPubSubTypes.h"
#include "mav_viewer/foxglove_protocol.hpp"
#include "mav_viewer_net/http_server.hpp"
#include "mav_viewer_net/websocket_server.hpp"

namespace mav::viewer {

namespace {

/// Command-line overrides of the config (unset: the config's value).
struct Flags {
  std::optional<int> websocket_port;
  std::optional<int> http_port;
  std::optional<std::string> bind_address;
  /// Where to write the two URLs once the servers listen (for `mav fly --view` with ports 0).
  std::string url_file;
};

monitor::ComponentHealth from_state(msg::ComponentState s) {
  switch (s) {
    case msg::COMPONENT_STARTING: return monitor::ComponentHealth::kStarting;
    case msg::COMPONENT_RUNNING: return monitor::ComponentHealth::kRunning;
    case msg::COMPONENT_DEGRADED: return monitor::ComponentHealth::kDegraded;
    case msg::COMPONENT_STOPPING: return monitor::ComponentHealth::kStopping;
  }
  return monitor::ComponentHealth::kDegraded;
}

runtime::Stream stream_of(Stage s) {
  switch (s) {
    case Stage::kCamera: return runtime::Stream::kFrontCompressed;
    case Stage::kVoPose: return runtime::Stream::kVoPose;
    case Stage::kDepth: return runtime::Stream::kDepthMap;
    case Stage::kState: return runtime::Stream::kState;
    case Stage::kObstacles: return runtime::Stream::kObstacleMap;
    case Stage::kTrajectory: return runtime::Stream::kTrajectory;
    case Stage::kWind: return runtime::Stream::kWindEstimate;
    case Stage::kTruth: return runtime::Stream::kGroundTruth;
    case Stage::kCount: break;
  }
  return runtime::Stream::kHeartbeat;
}

ViewerOptions with_flags(ViewerOptions o, const Flags& f) {
  if (f.websocket_port) o.websocket_port = *f.websocket_port;
  if (f.http_port) o.http_port = *f.http_port;
  if (f.bind_address) o.bind_address = *f.bind_address;
  o.validate();
  return o;
}

std::string url_host(const std::string& address) {
  return address.find(':') != std::string::npos ? "[" + address + "]" : address;
}

class ViewerComponent final : public runtime::Component {
 public:
  ViewerComponent(runtime::ComponentContext& ctx, const Flags& flags)
      : ctx_(ctx), options_(with_flags(ViewerOptions::from_config(ctx.config, runtime::source_dir()), flags)), url_file_(flags.url_file) {}

  void start() override {
    planner::TrajectoryLibrary library;
    if (!options_.library_file.empty()) library = planner::load_library(options_.library_file);
    view_ = std::make_unique<LiveView>(
        options_, ctx_.vehicle_id, std::move(library),
        [this](Stage s) { return runtime::ros_topic_name(ctx_.topic(stream_of(s))); },
        [this](foxglove::ClientId c, std::string payload, bool binary, bool droppable) {
          if (ws_) ws_->send(c, std::move(payload), binary, droppable, max_buffered_bytes());
        });

    if (options_.websocket_port >= 0) {
      net::WebSocketServer::Handlers h;
      h.on_open = [this](net::ConnectionId c) { view_->on_ws_open(c); };
      h.on_close = [this](net::ConnectionId c) { view_->on_ws_close(c); };
      h.on_message = [this](net::ConnectionId c, const std::string& p, bool binary) { view_->on_ws_message(c, p, binary); };
      h.on_error = [this](const std::string& what) {
        std::uint64_t suppressed = 0;
        if (ws_log_.allow(&suppressed)) ctx_.log.warn() << what;
      };
      ws_ = std::make_unique<net::WebSocketServer>(std::string(foxglove::kSubprotocol), std::move(h));
      const auto port = ws_->start(options_.bind_address, static_cast<std::uint16_t>(options_.websocket_port));
      ws_url_ = "ws://" + url_host(options_.bind_address) + ":" + std::to_string(port);
      view_->set_foxglove_url(ws_url_);
      ctx_.log.info() << "Foxglove WebSocket on " << ws_url_ << " (subprotocol " << foxglove::kSubprotocol << ")";
    }
    if (options_.http_port >= 0) {
      http_ = std::make_unique<net::HttpServer>(
          [this](const std::string& path, const net::HttpServer::Query& query) {
            HttpReply r = view_->http_get(path, query);
            return net::HttpResponse{r.status, std::move(r.content_type), std::move(r.body)};
          },
          8);  // idle pool threads cost nothing; a browser holds up to 6 connections
      const auto port = http_->start(options_.bind_address, static_cast<std::uint16_t>(options_.http_port));
      page_url_ = "http://" + url_host(options_.bind_address) + ":" + std::to_string(port) + "/";
      ctx_.log.info() << "live page on " << page_url_;
    }
    if (!url_file_.empty()) write_url_file();
    subscribe();
    encoder_ = std::jthread([this](std::stop_token stop) { encode_loop(stop); });
  }

  void stop() override {
    if (!url_file_.empty()) std::filesystem::remove(url_file_);
    encoder_ = {};
    camera_.reset();
    depth_.reset();
    vo_pose_.reset();
    state_.reset();
    truth_.reset();
    trajectory_.reset();
    obstacles_.reset();
    wind_.reset();
    heartbeats_.reset();
    if (http_) http_->stop();
    if (ws_) ws_->stop();
  }

 private:
  std::size_t max_buffered_bytes() const { return static_cast<std::size_t>(options_.max_client_buffer_kib * 1024.0); }
  std::int64_t now() const { return ctx_.clock.now_ns(); }

  void subscribe() {
    auto& p = ctx_.participant;
    const std::string& q = options_.qos_profile;
    camera_ = runtime::make_subscriber<sensor_msgs::msg::CompressedImagePubSubType>(
        p, ctx_.topic(runtime::Stream::kFrontCompressed), q,
        [this](const sensor_msgs::msg::CompressedImage& m, const runtime::ReceiveInfo&) { view_->on_camera(m, now()); },
        [](const sensor_msgs::msg::CompressedImage& m) -> std::optional<std::string> {
          if (m.data().empty()) return "empty compressed image";
          if (m.format().find("jpeg") == std::string::npos && m.format().find("png") == std::string::npos) {
            return "compressed image format '" + m.format() + "' (expected jpeg or png)";
          }
          return std::nullopt;
        });
    depth_ = runtime::make_subscriber<msg::DepthMapPubSubType>(
        p, ctx_.topic(runtime::Stream::kDepthMap), q,
        [this](const msg::DepthMap& m, const runtime::ReceiveInfo&) { view_->on_depth(m, now()); },
        [](const msg::DepthMap& m) { return msgconv::check_depth_pixels(m); });
    vo_pose_ = runtime::make_subscriber<msg::VoPosePubSubType>(
        p, ctx_.topic(runtime::Stream::kVoPose), q,
        [this](const msg::VoPose& m, const runtime::ReceiveInfo&) { view_->on_vo_pose(m, now()); });
    state_ = runtime::make_subscriber<msg::VehicleStatePubSubType>(
        p, ctx_.topic(runtime::Stream::kState), q,
        [this](const msg::VehicleState& m, const runtime::ReceiveInfo&) { view_->on_state(m, now()); });
    truth_ = runtime::make_subscriber<msg::GroundTruthPubSubType>(
        p, ctx_.topic(runtime::Stream::kGroundTruth), q,
        [this](const msg::GroundTruth& m, const runtime::ReceiveInfo&) { view_->on_truth(m, now()); });
    trajectory_ = runtime::make_subscriber<msg::TrajectoryPubSubType>(
        p, ctx_.topic(runtime::Stream::kTrajectory), q,
        [this](const msg::Trajectory& m, const runtime::ReceiveInfo&) { view_->on_trajectory(m, now()); });
    obstacles_ = runtime::make_subscriber<msg::ObstacleMapPubSubType>(
        p, ctx_.topic(runtime::Stream::kObstacleMap), q,
        [this](const msg::ObstacleMap& m, const runtime::ReceiveInfo&) { view_->on_obstacles(m, now()); },
        [](const msg::ObstacleMap& m) -> std::optional<std::string> {
          const std::size_t n = 3u * (static_cast<std::size_t>(m.counts()[0]) + m.counts()[1] + m.counts()[2]);
          if (m.occupied_w_m().size() != n) {
            return "obstacle map of " + std::to_string(m.occupied_w_m().size()) + " floats for " +
                   std::to_string(n / 3) + " voxels";
          }
          return std::nullopt;
        });
    wind_ = runtime::make_subscriber<msg::WindEstimatePubSubType>(
        p, ctx_.topic(runtime::Stream::kWindEstimate), q,
        [this](const msg::WindEstimate& m, const runtime::ReceiveInfo&) { view_->on_wind(m, now()); });
    // Heartbeats are keyed per component: depth 1 keeps each component's newest.
    heartbeats_ = runtime::make_subscriber<msg::HeartbeatPubSubType>(
        p, ctx_.topic(runtime::Stream::kHeartbeat), q,
        [this](const msg::Heartbeat& hb, const runtime::ReceiveInfo&) {
          if (hb.vehicle_id() != ctx_.vehicle_id || hb.component_name().empty()) return;
          monitor::HeartbeatSample s;
          s.component = hb.component_name();
          s.reported = from_state(hb.state());
          s.detail = hb.detail();
          s.cpu_percent = hb.cpu_percent();
          s.rss_bytes = hb.rss_bytes();
          s.uptime_ms = hb.uptime_ms();
          view_->on_heartbeat(s);
        });
  }

  void encode_loop(std::stop_token stop) {
    const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(1.0 / options_.page_rate_hz));
    std::mutex wait_mutex;
    std::condition_variable_any cv;
    auto next = std::chrono::steady_clock::now();
    auto next_report = next + std::chrono::seconds(10);
    auto& page_frames = ctx_.counters.get("page.frames");
    auto& ws_sent = ctx_.counters.get("foxglove.messages");
    auto& ws_dropped = ctx_.counters.get("foxglove.dropped");
    auto& errors = ctx_.counters.get("encode.errors");
    while (!stop.stop_requested()) {
      next += period;
      const auto now_steady = std::chrono::steady_clock::now();
      if (next < now_steady) next = now_steady;  // behind: skip ticks, never catch up in a burst
      {
        std::unique_lock<std::mutex> lock(wait_mutex);
        if (cv.wait_until(lock, stop, next, [] { return false; })) break;
      }
      if (stop.stop_requested()) break;
      if (ws_) view_->set_ws_stats(ws_->connections(), ws_->dropped());
      view_->tick(now());
      const LiveView::Stats s = view_->stats();
      page_frames.store(s.page_frames);
      ws_sent.store(s.ws_messages);
      ws_dropped.store(ws_ ? ws_->dropped() : 0);
      errors.store(s.encode_errors);
      if (std::chrono::steady_clock::now() >= next_report) {
        next_report += std::chrono::seconds(10);
        ctx_.log.info() << "page " << s.page_frames << " frames, " << s.page_rate_hz << " Hz fetched; Foxglove "
                        << (ws_ ? ws_->connections() : 0) << " client(s), " << s.ws_messages << " messages, "
                        << (ws_ ? ws_->dropped() : 0) << " dropped; " << s.encode_errors << " encode errors";
      }
    }
  }

  runtime::ComponentContext& ctx_;
  ViewerOptions options_;
  std::string url_file_;
  std::unique_ptr<LiveView> view_;
  std::unique_ptr<net::WebSocketServer> ws_;
  std::unique_ptr<net::HttpServer> http_;
  /// Two lines, `page <url>` and `foxglove <url>` (a server that is off: no line), written whole
  /// (temporary name, then rename): a reader polling for the file never sees half of it.
  void write_url_file() {
    std::string text;
    if (!page_url_.empty()) text += "page " + page_url_ + "\n";
    if (!ws_url_.empty()) text += "foxglove " + ws_url_ + "\n";
    files::write_file_atomically(url_file_, text);
  }

  std::string ws_url_, page_url_;
  runtime::RateLimiter ws_log_{std::chrono::seconds(5)};
  runtime::Subscriber<sensor_msgs::msg::CompressedImagePubSubType> camera_;
  runtime::Subscriber<msg::DepthMapPubSubType> depth_;
  runtime::Subscriber<msg::VoPosePubSubType> vo_pose_;
  runtime::Subscriber<msg::VehicleStatePubSubType> state_;
  runtime::Subscriber<msg::GroundTruthPubSubType> truth_;
  runtime::Subscriber<msg::TrajectoryPubSubType> trajectory_;
  runtime::Subscriber<msg::ObstacleMapPubSubType> obstacles_;
  runtime::Subscriber<msg::WindEstimatePubSubType> wind_;
  runtime::Subscriber<msg::HeartbeatPubSubType> heartbeats_;
  std::jthread encoder_;
};

}  // namespace

}  // namespace mav::viewer

int main(int argc, char** argv) {
  auto flags = std::make_shared<mav::viewer::Flags>();
  mav::runtime::ComponentSpec spec;
  spec.name = "viewer";
  spec.summary =
      "mav_viewer: live view on the base station: Foxglove WebSocket (camera, depth in inverted jet, poses, "
      "trajectory library, obstacle maps, wind, stage rates) and a live web page";
  spec.add_options = [flags](CLI::App& app) {
    app.add_option("--ws-port", flags->websocket_port, "Foxglove WebSocket port (0: any free one, -1: off)");
    app.add_option("--http-port", flags->http_port, "live page port (0: any free one, -1: off)");
    app.add_option("--bind-address", flags->bind_address, "address both servers listen on (default 127.0.0.1)");
    app.add_option("--url-file", flags->url_file,
                   "once listening, write 'page URL' and 'foxglove URL' lines to this file (removed on stop)");
  };
  spec.create = [flags](mav::runtime::ComponentContext& ctx) -> std::unique_ptr<mav::runtime::Component> {
    return std::make_unique<mav::viewer::ViewerComponent>(ctx, *flags);
  };
  return mav::runtime::run_component(argc, argv, spec);
}
