// mav_monitor: the base station's view of system health. Subscribes to every component's
// heartbeat (and, optionally, to the front camera and IMU, validated as any consumer does), logs
// a table, and reports itself DEGRADED while an expected component is missing or silent.
#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <thread>

#include "mav_monitor/health_table.hpp"
#include "mav_runtime/component.hpp"
#include "mav_runtime/log.hpp"
#include "mav_runtime/pubsub.hpp"
#include "mav_runtime/rate_meter.hpp"
#include "mav_runtime/validators.hpp"
#include "mav_systemPubSubTypes.h"
#include "sensor_msgsPubSubTypes.h"

namespace mav::monitor {

namespace {

ComponentHealth from_state(msg::ComponentState s) {
  switch (s) {
    case msg::COMPONENT_STARTING: return ComponentHealth::kStarting;
    case msg::COMPONENT_RUNNING: return ComponentHealth::kRunning;
    case msg::COMPONENT_DEGRADED: return ComponentHealth::kDegraded;
    case msg::COMPONENT_STOPPING: return ComponentHealth::kStopping;
  }
  return ComponentHealth::kDegraded;
}

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

class MonitorComponent final : public runtime::Component {
 public:
  explicit MonitorComponent(runtime::ComponentContext& ctx)
      : ctx_(ctx),
        options_(MonitorOptions::from_config(ctx.config)),
        table_(options_),
        refused_(ctx.counters.get("heartbeats.refused_table_full")) {}

  void start() override {
    heartbeats_ = runtime::make_subscriber<msg::HeartbeatPubSubType>(
        ctx_.participant, ctx_.topic(runtime::Stream::kHeartbeat), "status",
        [this](const msg::Heartbeat& hb, const runtime::ReceiveInfo&) { on_heartbeat(hb); },
        [this](const msg::Heartbeat& hb) -> std::optional<std::string> {
          if (hb.vehicle_id() != ctx_.vehicle_id) return "heartbeat of vehicle '" + hb.vehicle_id() + "'";
          if (hb.component_name().empty()) return "heartbeat without a component name";
          return std::nullopt;
        });
    if (options_.watch_sensors) {
      images_ = runtime::make_subscriber<sensor_msgs::msg::ImagePubSubType>(
          ctx_.participant, ctx_.topic(runtime::Stream::kFrontImage), "sensor",
          [this](const sensor_msgs::msg::Image&, const runtime::ReceiveInfo&) { arrived(image_rate_); },
          [this](const sensor_msgs::msg::Image& m) -> std::optional<std::string> {
            if (auto bad = runtime::check_image(m)) return bad;
            return image_order_.check(runtime::StampOrder::to_ns(m.header().stamp().sec(), m.header().stamp().nanosec()));
          });
      imu_ = runtime::make_subscriber<sensor_msgs::msg::ImuPubSubType>(
          ctx_.participant, ctx_.topic(runtime::Stream::kImu), "sensor",
          [this](const sensor_msgs::msg::Imu&, const runtime::ReceiveInfo&) { arrived(imu_rate_); },
          [this](const sensor_msgs::msg::Imu& m) -> std::optional<std::string> {
            if (auto bad = runtime::check_imu(m)) return bad;
            return imu_order_.check(runtime::StampOrder::to_ns(m.header().stamp().sec(), m.header().stamp().nanosec()));
          });
    }
    reporter_ = std::jthread([this](std::stop_token stop) { report_loop(stop); });
  }

  void stop() override {
    reporter_ = {};
    heartbeats_.reset();
    images_.reset();
    imu_.reset();
  }

  runtime::Health health() const override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (options_.expect_components.empty() || table_.all_healthy(steady_ns())) return {};
    std::string missing;
    for (const auto& r : table_.rows(steady_ns())) {
      if (r.name == ctx_.instance_name) continue;  // its own heartbeat says what this very check finds
      if (r.health != ComponentHealth::kRunning) missing += (missing.empty() ? "" : ", ") + r.name + " " + to_string(r.health);
    }
    return {true, missing};
  }

 private:
  void on_heartbeat(const msg::Heartbeat& hb) {
    HeartbeatSample s;
    s.component = hb.component_name();
    s.reported = from_state(hb.state());
    s.detail = hb.detail();
    s.cpu_percent = hb.cpu_percent();
    s.rss_bytes = hb.rss_bytes();
    s.uptime_ms = hb.uptime_ms();
    for (const auto& c : hb.counters()) s.counters.emplace_back(c.name(), c.value());
    std::lock_guard<std::mutex> lock(mutex_);
    if (!table_.on_heartbeat(s, steady_ns())) {
      ++refused_;
      std::uint64_t suppressed = 0;
      if (refused_log_.allow(&suppressed)) {
        ctx_.log.warn() << "heartbeat of '" << s.component << "' not listed: " << options_.max_unexpected_components
                        << " components beyond the expected ones are listed already"
                        << (suppressed ? " (" + std::to_string(suppressed) + " more)" : std::string());
      }
    }
  }

  void arrived(runtime::RateMeter& meter) {
    std::lock_guard<std::mutex> lock(mutex_);
    meter.add_arrival_ns(steady_ns());
  }

  void report_loop(std::stop_token stop) {
    const auto period = std::chrono::duration<double>(options_.report_period_s);
    std::mutex wait_mutex;
    std::condition_variable_any cv;
    while (!stop.stop_requested()) {
      std::unique_lock<std::mutex> wait_lock(wait_mutex);
      if (cv.wait_for(wait_lock, stop, period, [] { return false; })) break;
      if (stop.stop_requested()) break;
      std::lock_guard<std::mutex> lock(mutex_);
      std::string text = format_table(table_.rows(steady_ns()));
      if (options_.watch_sensors) {
        char line[160];
        std::snprintf(line, sizeof line, "\nstreams: front camera %.1f Hz (%llu, %llu rejected), imu %.1f Hz (%llu, %llu rejected)",
                      image_rate_.stats().rate_hz, static_cast<unsigned long long>(images_.received()),
                      static_cast<unsigned long long>(images_.rejected()), imu_rate_.stats().rate_hz,
                      static_cast<unsigned long long>(imu_.received()), static_cast<unsigned long long>(imu_.rejected()));
        text += line;
      }
      ctx_.log.info() << "system health\n" << text;
    }
  }

  runtime::ComponentContext& ctx_;
  MonitorOptions options_;
  mutable std::mutex mutex_;
  HealthTable table_;
  std::atomic<std::uint64_t>& refused_;
  runtime::RateLimiter refused_log_;
  runtime::RateMeter image_rate_{200};
  runtime::RateMeter imu_rate_{2000};
  runtime::StampOrder image_order_;
  runtime::StampOrder imu_order_;
  runtime::Subscriber<msg::HeartbeatPubSubType> heartbeats_;
  runtime::Subscriber<sensor_msgs::msg::ImagePubSubType> images_;
  runtime::Subscriber<sensor_msgs::msg::ImuPubSubType> imu_;
  std::jthread reporter_;
};

}  // namespace

}  // namespace mav::monitor

int main(int argc, char** argv) {
  mav::runtime::ComponentSpec spec;
  spec.name = "monitor";
  spec.summary = "mav_monitor: system health from heartbeats; front camera and IMU rates, validated";
  spec.create = [](mav::runtime::ComponentContext& ctx) -> std::unique_ptr<mav::runtime::Component> {
    return std::make_unique<mav::monitor::MonitorComponent>(ctx);
  };
  return mav::runtime::run_component(argc, argv, spec);
}
