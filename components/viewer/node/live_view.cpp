#include "live_view.hpp"

#include <chrono>
#include <cmath>

#include "mav_msgconv/depth_map_conversions.hpp"
#include "mav_viewer/depth_view.hpp"

namespace mav::viewer {

namespace {

/// The semi-dense map (only its pixels with an estimate travel) as the inverted-jet picture.
cv::Mat depth_jet(const msg::DepthMap& m, const sensors::DepthColormapOptions& colours) {
  const msgconv::DenseDepth dense = msgconv::to_dense_depth(m);
  const float* inv = dense.inv_depth_per_m.ptr<float>();
  return inverse_depth_to_jet(std::span<const float>(inv, dense.inv_depth_per_m.total()), m.width(), m.height(), colours);
}

using foxglove::Pose;

std::int64_t stamp_ns(const builtin_interfaces::msg::Time& t) {
  return static_cast<std::int64_t>(t.sec()) * 1'000'000'000 + t.nanosec();
}

double yaw_of(const std::array<double, 4>& q_xyzw) {
  const double x = q_xyzw[0], y = q_xyzw[1], z = q_xyzw[2], w = q_xyzw[3];
  return std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
}

/// Heading of a camera's optical axis (+z of cam) in the world: the third column of R_w_c.
double camera_yaw_of(const std::array<double, 4>& q_xyzw) {
  const double x = q_xyzw[0], y = q_xyzw[1], z = q_xyzw[2], w = q_xyzw[3];
  return std::atan2(2.0 * (y * z - w * x), 2.0 * (x * z + w * y));
}

Pose pose_of(const std::array<double, 3>& p, const std::array<double, 4>& q) { return Pose{p, q}; }

constexpr double kMiB = 1024.0 * 1024.0;

const char* stage_name(Stage s) {
  switch (s) {
    case Stage::kCamera: return "camera";
    case Stage::kVoPose: return "vo pose";
    case Stage::kDepth: return "depth map";
    case Stage::kState: return "state";
    case Stage::kObstacles: return "obstacle map";
    case Stage::kTrajectory: return "trajectory";
    case Stage::kWind: return "wind estimate";
    case Stage::kTruth: return "ground truth";
    case Stage::kCount: break;
  }
  return "?";
}

std::shared_ptr<const std::string> as_shared(const std::vector<std::uint8_t>& bytes) {
  return std::make_shared<const std::string>(bytes.begin(), bytes.end());
}

}  // namespace

std::int64_t steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

LiveView::LiveView(const ViewerOptions& options, std::string vehicle_id, planner::TrajectoryLibrary library,
                   std::function<std::string(Stage)> topic_of, WsSend ws_send)
    : options_(options),
      vehicle_id_(std::move(vehicle_id)),
      library_(std::move(library)),
      topic_of_(std::move(topic_of)),
      ws_send_(std::move(ws_send)),
      meters_(static_cast<std::size_t>(Stage::kCount)),
      health_(monitor::MonitorOptions{}),
      session_("mav_viewer " + vehicle_id_, std::to_string(steady_now_ns())),
      path_estimated_(static_cast<std::size_t>(options.map.max_path_points), options.map.path_step_m),
      path_truth_(static_cast<std::size_t>(options.map.max_path_points), options.map.path_step_m) {
  namespace fg = foxglove;
  const std::string p = "/" + vehicle_id_ + "/";
  auto add = [&](Ch ch, const std::string& topic, std::string_view schema) {
    channels_.resize(kChCount);
    channels_[ch].id = session_.add_channel(topic, std::string(fg::kJsonEncoding), std::string(schema),
                                            fg::json_schema(schema));
  };
  add(kChCamera, p + "camera/front/image_raw/compressed", fg::kCompressedImageSchema);
  add(kChDepth, p + "vo/depth/inverted_jet", fg::kCompressedImageSchema);
  add(kChVoPose, p + "vo/pose", fg::kPoseInFrameSchema);
  add(kChState, p + "state/pose", fg::kPoseInFrameSchema);
  add(kChTruth, p + "sim/ground_truth/pose", fg::kPoseInFrameSchema);
  add(kChTrajectory, p + "plan/trajectory", fg::kPosesInFrameSchema);
  add(kChLibrary, p + "plan/library", fg::kSceneUpdateSchema);
  add(kChObstMean, p + "map/obstacles/mean", fg::kPointCloudSchema);
  add(kChObstNear, p + "map/obstacles/near", fg::kPointCloudSchema);
  add(kChObstFar, p + "map/obstacles/far", fg::kPointCloudSchema);
  add(kChWind, p + "control/wind", fg::kWindEstimateSchema);
  add(kChRates, p + "viewer/rates", fg::kStageRatesSchema);
  LivePageInfo info;
  info.vehicle_id = vehicle_id_;
  info.poll_rate_hz = 2.0 * options_.page_rate_hz;  // news comes at the page rate: ask twice as often
  page_html_ = live_page_html(info);
}

// --- DDS side -------------------------------------------------------------------------------

void LiveView::arrived(Stage stage) {
  const std::int64_t now = steady_now_ns();
  std::lock_guard<std::mutex> lock(rates_mutex_);
  StageMeter& m = meters_[static_cast<std::size_t>(stage)];
  m.meter.add_arrival_ns(now);
  ++m.count;
  m.last_ns = now;
}

template <class T>
static Arrival<T> arrival(const T& m, std::int64_t clock_ns) {
  return Arrival<T>{std::make_shared<const T>(m), clock_ns};
}

void LiveView::on_camera(const sensor_msgs::msg::CompressedImage& m, std::int64_t clock_ns) {
  camera_.put(arrival(m, clock_ns));
  arrived(Stage::kCamera);
}
void LiveView::on_depth(const msg::DepthMap& m, std::int64_t clock_ns) {
  depth_.put(arrival(m, clock_ns));
  arrived(Stage::kDepth);
}
void LiveView::on_vo_pose(const msg::VoPose& m, std::int64_t clock_ns) {
  vo_pose_.put(arrival(m, clock_ns));
  arrived(Stage::kVoPose);
}
void LiveView::on_state(const msg::VehicleState& m, std::int64_t clock_ns) {
  state_.put(arrival(m, clock_ns));
  arrived(Stage::kState);
}
void LiveView::on_truth(const msg::GroundTruth& m, std::int64_t clock_ns) {
  truth_.put(arrival(m, clock_ns));
  arrived(Stage::kTruth);
}
void LiveView::on_trajectory(const msg::Trajectory& m, std::int64_t clock_ns) {
  trajectory_.put(arrival(m, clock_ns));
  arrived(Stage::kTrajectory);
}
void LiveView::on_obstacles(const msg::ObstacleMap& m, std::int64_t clock_ns) {
  obstacles_.put(arrival(m, clock_ns));
  arrived(Stage::kObstacles);
}
void LiveView::on_wind(const msg::WindEstimate& m, std::int64_t clock_ns) {
  wind_.put(arrival(m, clock_ns));
  arrived(Stage::kWind);
}
void LiveView::on_heartbeat(const monitor::HeartbeatSample& hb) {
  std::lock_guard<std::mutex> lock(rates_mutex_);
  health_.on_heartbeat(hb, steady_now_ns());
}

// --- WebSocket side ------------------------------------------------------------------------

void LiveView::send_all(const std::vector<foxglove::TextOut>& texts) {
  for (const auto& t : texts) ws_send_(t.client, t.text, /*binary=*/false, /*droppable=*/false);
}

void LiveView::on_ws_open(foxglove::ClientId client) {
  std::lock_guard<std::mutex> lock(session_mutex_);
  send_all(session_.open(client));
}
void LiveView::on_ws_close(foxglove::ClientId client) {
  std::lock_guard<std::mutex> lock(session_mutex_);
  session_.close(client);
}
void LiveView::on_ws_message(foxglove::ClientId client, const std::string& payload, bool binary) {
  std::lock_guard<std::mutex> lock(session_mutex_);
  send_all(binary ? session_.receive_binary(client) : session_.receive_text(client, payload));
}

bool LiveView::ws_due(Ch ch, std::uint64_t seq) {
  std::lock_guard<std::mutex> lock(session_mutex_);
  const ChannelState& c = channels_[ch];
  if (!session_.advertised(c.id) || !session_.has_subscribers(c.id)) return false;
  return seq != c.sent_seq || session_.subscribe_generation(c.id) != c.sent_generation;
}

void LiveView::ws_publish(Ch ch, std::uint64_t seq, std::int64_t receive_t_ns, const std::string& payload) {
  std::lock_guard<std::mutex> lock(session_mutex_);
  ChannelState& c = channels_[ch];
  const auto t = static_cast<std::uint64_t>(receive_t_ns < 0 ? 0 : receive_t_ns);
  for (const foxglove::Delivery& d : session_.subscribers(c.id)) {
    ws_send_(d.client, foxglove::message_data_frame_string(d.subscription_id, t, payload), /*binary=*/true,
             /*droppable=*/true);
    ++ws_messages_;
  }
  c.sent_seq = seq;
  c.sent_generation = session_.subscribe_generation(c.id);
}

// --- The encoder tick ---------------------------------------------------------------------

void LiveView::tick(std::int64_t clock_ns) {
  const std::int64_t steady = steady_now_ns();
  {  // advertise what carries data (the rates channel always does)
    std::lock_guard<std::mutex> lock(session_mutex_);
    const std::uint64_t seqs[kChCount] = {camera_.seq(), depth_.seq(),      vo_pose_.seq(),    state_.seq(),
                                          truth_.seq(),  trajectory_.seq(), trajectory_.seq(), obstacles_.seq(),
                                          obstacles_.seq(), obstacles_.seq(), wind_.seq(),     1};
    for (int ch = 0; ch < kChCount; ++ch) {
      if (seqs[ch] > 0 && !session_.advertised(channels_[ch].id)) send_all(session_.advertise(channels_[ch].id));
    }
  }
  // The flown paths grow whoever watches, so a page opened mid-flight shows the whole flight.
  if (auto s = state_.take_newer(path_state_seq_); s && s->msg->valid()) {
    path_estimated_.add(s->msg->pos_w_m()[0], s->msg->pos_w_m()[1]);
  }
  if (auto g = truth_.take_newer(path_truth_seq_)) path_truth_.add(g->msg->pos_w_m()[0], g->msg->pos_w_m()[1]);

  try {
    encode_ws(clock_ns);
  } catch (const std::exception&) {
    ++encode_errors_;
  }
  if (steady - last_rates_ns_ >= 1'000'000'000) {
    last_rates_ns_ = steady;
    const auto stages = stage_rates(steady);
    const auto comps = components(steady);
    if (ws_due(kChRates, static_cast<std::uint64_t>(steady))) {
      ws_publish(kChRates, static_cast<std::uint64_t>(steady), clock_ns,
                 foxglove::stage_rates_json(clock_ns, stages, comps));
    }
  }
  try {
    encode_page(steady);
  } catch (const std::exception&) {
    ++encode_errors_;
  }
}

void LiveView::encode_ws(std::int64_t clock_ns) {
  namespace fg = foxglove;
  if (auto [a, seq] = camera_.snapshot(); a && ws_due(kChCamera, seq)) {
    const auto& m = *a->msg;
    const std::string frame = m.header().frame_id().empty() ? "cam_front" : m.header().frame_id();
    ws_publish(kChCamera, seq, a->receive_t_ns,
               fg::compressed_image_json(stamp_ns(m.header().stamp()), frame, m.format(), m.data()));
  }
  if (auto [a, seq] = depth_.snapshot(); a && ws_due(kChDepth, seq)) {
    const auto& m = *a->msg;
    const auto png = encode_png(depth_jet(m, options_.depth_colours),
                                options_.png_compression);
    ws_publish(kChDepth, seq, a->receive_t_ns,
               fg::compressed_image_json(m.header().t_ns(), m.header().frame_id(), "png", png));
  }
  if (auto [a, seq] = vo_pose_.snapshot(); a && ws_due(kChVoPose, seq)) {
    const auto& m = *a->msg;
    ws_publish(kChVoPose, seq, a->receive_t_ns,
               fg::pose_in_frame_json(m.header().t_ns(), "world", pose_of(m.pos_w_m(), m.quat_w_c())));
  }
  if (auto [a, seq] = state_.snapshot(); a && ws_due(kChState, seq)) {
    const auto& m = *a->msg;
    ws_publish(kChState, seq, a->receive_t_ns,
               fg::pose_in_frame_json(m.header().t_ns(), "world", pose_of(m.pos_w_m(), m.quat_w_b())));
  }
  if (auto [a, seq] = truth_.snapshot(); a && ws_due(kChTruth, seq)) {
    const auto& m = *a->msg;
    ws_publish(kChTruth, seq, a->receive_t_ns,
               fg::pose_in_frame_json(m.header().t_ns(), "world", pose_of(m.pos_w_m(), m.quat_w_b())));
  }
  if (auto [a, seq] = trajectory_.snapshot(); a) {
    const auto& m = *a->msg;
    if (ws_due(kChTrajectory, seq)) {
      std::vector<Pose> poses;
      for (const auto& q : m.points()) poses.push_back(Pose{q.pos_w_m(), fg::yaw_quaternion_xyzw(q.yaw_rad())});
      ws_publish(kChTrajectory, seq, a->receive_t_ns, fg::poses_in_frame_json(m.header().t_ns(), "world", poses));
    }
    if (ws_due(kChLibrary, seq)) {
      std::vector<fg::SceneLines> lines;
      if (m.library_index() >= 0 && !m.points().empty() && library_.size() > 0) {
        fg::SceneLines all;
        all.type = fg::SceneLines::Type::kList;
        all.thickness_m = 0.02;
        all.rgba = {0.6, 0.6, 0.6, 0.6};
        for (const auto& t : place_library(library_, m.points()[0].pos_w_m(), m.points()[0].yaw_rad())) {
          for (std::size_t k = 1; k < t.size(); ++k) {
            all.points_m.push_back(t[k - 1]);
            all.points_m.push_back(t[k]);
          }
        }
        lines.push_back(std::move(all));
      }
      fg::SceneLines chosen;
      chosen.thickness_m = 0.08;
      chosen.rgba = {1.0, 0.0, 1.0, 1.0};
      for (const auto& q : m.points()) chosen.points_m.push_back(q.pos_w_m());
      lines.push_back(std::move(chosen));
      ws_publish(kChLibrary, seq, a->receive_t_ns,
                 fg::scene_update_json(m.header().t_ns(), "world", "trajectory_library", lines));
    }
  }
  if (auto [a, seq] = obstacles_.snapshot(); a) {
    const auto& m = *a->msg;
    std::size_t first = 0;
    const Ch chs[3] = {kChObstMean, kChObstNear, kChObstFar};
    for (int h = 0; h < 3; ++h) {
      const std::size_t n = 3u * m.counts()[h];
      if (ws_due(chs[h], seq)) {
        ws_publish(chs[h], seq, a->receive_t_ns,
                   fg::point_cloud_json(m.header().t_ns(), "world",
                                        std::span<const float>(m.occupied_w_m().data() + first, n)));
      }
      first += n;
    }
  }
  if (auto [a, seq] = wind_.snapshot(); a && ws_due(kChWind, seq)) {
    const auto& m = *a->msg;
    fg::WindView w;
    w.t_ns = m.header().t_ns();
    w.bias = m.bias();
    w.error_variance = m.error_variance();
    w.window_size = m.window_size();
    w.applied = m.applied();
    ws_publish(kChWind, seq, a->receive_t_ns, fg::wind_estimate_json(w));
  }
  (void)clock_ns;
}

MapScene LiveView::map_scene() {
  MapScene scene;
  const auto state = state_.get();
  const auto truth = truth_.get();
  const auto vo = vo_pose_.get();
  if (state && state->msg->valid()) {
    scene.vehicle = MapVehicle{state->msg->pos_w_m()[0], state->msg->pos_w_m()[1], state->msg->yaw_rad()};
  } else if (truth) {
    scene.vehicle = MapVehicle{truth->msg->pos_w_m()[0], truth->msg->pos_w_m()[1], yaw_of(truth->msg->quat_w_b())};
  } else if (vo) {
    scene.vehicle = MapVehicle{vo->msg->pos_w_m()[0], vo->msg->pos_w_m()[1], camera_yaw_of(vo->msg->quat_w_c())};
  }
  scene.path_estimated.assign(path_estimated_.points().begin(), path_estimated_.points().end());
  scene.path_truth.assign(path_truth_.points().begin(), path_truth_.points().end());
  if (auto o = obstacles_.get()) {
    const auto& m = *o->msg;
    const auto& v = m.occupied_w_m();
    for (std::uint32_t i = 0; i < m.counts()[0]; ++i) scene.occupied_mean.push_back({v[3 * i], v[3 * i + 1]});
    for (std::uint32_t i = m.counts()[0]; i < m.counts()[0] + m.counts()[1]; ++i) {
      scene.occupied_near.push_back({v[3 * i], v[3 * i + 1]});
    }
  }
  if (auto t = trajectory_.get(); t && !t->msg->points().empty()) {
    const auto& m = *t->msg;
    if (m.library_index() >= 0 && library_.size() > 0) {
      for (const auto& line : place_library(library_, m.points()[0].pos_w_m(), m.points()[0].yaw_rad())) {
        std::vector<PointXY> xy;
        for (const auto& p : line) xy.push_back({p[0], p[1]});
        scene.library.push_back(std::move(xy));
      }
    }
    for (const auto& q : m.points()) scene.chosen.push_back({q.pos_w_m()[0], q.pos_w_m()[1]});
  }
  return scene;
}

void LiveView::encode_page(std::int64_t steady) {
  std::vector<foxglove::StageRate> stages = stage_rates(steady);
  std::vector<foxglove::ComponentView> comps = components(steady);
  bool changed = false;
  if (page_active(steady)) {
    if (auto [a, seq] = camera_.snapshot(); a && seq != page_camera_seq_) {
      auto bytes = as_shared(a->msg->data());
      std::lock_guard<std::mutex> lock(page_mutex_);
      camera_bytes_ = std::move(bytes);
      camera_type_ = a->msg->format() == "png" ? "image/png" : "image/jpeg";
      status_.camera_seq = page_camera_seq_ = seq;
      changed = true;
    }
    if (auto [a, seq] = depth_.snapshot(); a && seq != page_depth_seq_) {
      const auto& m = *a->msg;
      auto png = as_shared(encode_png(
          depth_jet(m, options_.depth_colours),
          options_.png_compression));
      std::lock_guard<std::mutex> lock(page_mutex_);
      depth_png_ = std::move(png);
      status_.depth_seq = page_depth_seq_ = seq;
      changed = true;
    }
    const std::uint64_t map_inputs =
        state_.seq() + truth_.seq() + vo_pose_.seq() + trajectory_.seq() + obstacles_.seq();
    if (map_inputs != map_inputs_seq_ || !map_png_) {
      map_inputs_seq_ = map_inputs;
      auto png = as_shared(encode_png(render_top_down_map(map_scene(), options_.map), options_.png_compression));
      std::lock_guard<std::mutex> lock(page_mutex_);
      map_png_ = std::move(png);
      ++status_.map_seq;
      changed = true;
    }
  }
  std::lock_guard<std::mutex> lock(page_mutex_);
  if (changed) ++status_.frame;
  page_stages_ = std::move(stages);
  page_components_ = std::move(comps);
}

bool LiveView::page_active(std::int64_t steady_ns) const {
  const std::int64_t last = last_request_ns_.load();
  return last >= 0 && static_cast<double>(steady_ns - last) <= options_.page_idle_s * 1e9;
}

std::vector<foxglove::StageRate> LiveView::stage_rates(std::int64_t steady_ns) {
  std::vector<foxglove::StageRate> out;
  std::lock_guard<std::mutex> lock(rates_mutex_);
  for (int s = 0; s < static_cast<int>(Stage::kCount); ++s) {
    const StageMeter& m = meters_[static_cast<std::size_t>(s)];
    foxglove::StageRate r;
    r.name = stage_name(static_cast<Stage>(s));
    r.topic = topic_of_ ? topic_of_(static_cast<Stage>(s)) : "";
    r.count = m.count;
    r.age_s = m.last_ns < 0 ? -1.0 : static_cast<double>(steady_ns - m.last_ns) * 1e-9;
    r.rate_hz = (m.last_ns >= 0 && r.age_s <= options_.stale_after_s) ? m.meter.stats().rate_hz : 0.0;
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<foxglove::ComponentView> LiveView::components(std::int64_t steady_ns) {
  std::vector<foxglove::ComponentView> out;
  std::lock_guard<std::mutex> lock(rates_mutex_);
  for (const monitor::ComponentRow& r : health_.rows(steady_ns)) {
    out.push_back({r.name, monitor::to_string(r.health), r.cpu_percent, static_cast<double>(r.rss_bytes) / kMiB});
  }
  return out;
}

// --- HTTP side -------------------------------------------------------------------------------

HttpReply LiveView::http_get(const std::string& path, const std::map<std::string, std::string>& query) {
  const std::int64_t now = steady_now_ns();
  last_request_ns_.store(now);
  std::lock_guard<std::mutex> lock(page_mutex_);
  if (path == "/" || path == "/index.html") return {200, "text/html; charset=utf-8", page_html_};
  auto image = [](const std::shared_ptr<const std::string>& bytes, const char* type, const char* what) -> HttpReply {
    if (!bytes) return {404, "text/plain", std::string("no ") + what + " yet\n"};
    return {200, type, *bytes};
  };
  auto camera_served = [&] {
    if (status_.camera_seq == last_served_camera_seq_) return;
    last_served_camera_seq_ = status_.camera_seq;
    page_meter_.add_arrival_ns(now);
    last_page_frame_ns_ = now;
  };
  if (path == "/live.json") {
    LiveStatus s = status_;
    const bool fresh = last_page_frame_ns_ >= 0 && now - last_page_frame_ns_ <= 2'000'000'000;
    s.page_rate_hz = fresh ? page_meter_.stats().rate_hz : 0.0;
    s.t_ns = now;
    // The images the page does not show yet (its sequence numbers in the query; absent or
    // unreadable: it shows none).
    auto shown = [&](const char* key) -> std::uint64_t {
      const auto it = query.find(key);
      if (it == query.end()) return 0;
      try {
        return std::stoull(it->second);
      } catch (const std::exception&) {
        return 0;
      }
    };
    std::vector<PageImage> images;
    if (camera_bytes_ && shown("camera") != status_.camera_seq) {
      images.push_back({"camera", status_.camera_seq, camera_type_, camera_bytes_.get()});
      camera_served();
    }
    if (depth_png_ && shown("depth") != status_.depth_seq) {
      images.push_back({"depth", status_.depth_seq, "image/png", depth_png_.get()});
    }
    if (map_png_ && shown("map") != status_.map_seq) {
      images.push_back({"map", status_.map_seq, "image/png", map_png_.get()});
    }
    // Not the bare "application/json": cpp-httplib compresses that type (brotli for a browser),
    // which cost 3/4 of the viewer's CPU on base64 images that do not compress anyway.
    return {200, "application/json; charset=utf-8", live_status_json(s, page_stages_, page_components_, images)};
  }
  if (path == "/camera.jpg") {
    if (camera_bytes_) camera_served();
    return image(camera_bytes_, camera_type_.c_str(), "camera frame");
  }
  if (path == "/depth.png") return image(depth_png_, "image/png", "depth map");
  if (path == "/map.png") return image(map_png_, "image/png", "map");
  return {404, "text/plain", "not found: " + path + " (the live view is at /)\n"};
}

void LiveView::set_foxglove_url(std::string url) {
  LivePageInfo info;
  info.vehicle_id = vehicle_id_;
  info.poll_rate_hz = 2.0 * options_.page_rate_hz;  // news comes at the page rate: ask twice as often
  info.foxglove_url = url;
  std::lock_guard<std::mutex> lock(page_mutex_);
  foxglove_url_ = std::move(url);
  page_html_ = live_page_html(info);
}

void LiveView::set_ws_stats(std::uint64_t clients, std::uint64_t dropped) {
  std::lock_guard<std::mutex> lock(page_mutex_);
  status_.ws_clients = clients;
  status_.ws_dropped = dropped;
}

LiveView::Stats LiveView::stats() const {
  Stats s;
  std::lock_guard<std::mutex> lock(page_mutex_);
  s.page_frames = status_.frame;
  const bool fresh = last_page_frame_ns_ >= 0 && steady_now_ns() - last_page_frame_ns_ <= 2'000'000'000;
  s.page_rate_hz = fresh ? page_meter_.stats().rate_hz : 0.0;
  s.ws_messages = ws_messages_.load();
  s.encode_errors = encode_errors_.load();
  return s;
}

}  // namespace mav::viewer
