#pragma once
// The system's health as the heartbeats tell it: which components are alive, their state,
// CPU, memory and counters, and which expected ones are missing or have gone silent.
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "mav_config/config.hpp"

namespace mav::monitor {

struct MonitorOptions {
  double report_period_s = 2.0;               // how often the table is logged
  double stale_after_s = 3.0;                 // a heartbeat older than this means the component is gone
  std::vector<std::string> expect_components; // instance names that must be present
  bool watch_sensors = true;                  // subscribe to the front camera and IMU, report rates
  /// Components not in expect_components (a viewer, a recorder, a tool) are listed too, at most
  /// this many at a time: a faulty peer sending heartbeats of made-up names (mav fly --garbage
  /// does) would otherwise grow the table without end.
  int max_unexpected_components = 32;
  /// An unexpected component silent this long is forgotten (an expected one stays, STALE).
  double forget_after_s = 30.0;

  static MonitorOptions from_config(const config::Node& node);
  void validate(const config::Node& node) const;
};

enum class ComponentHealth { kStarting, kRunning, kDegraded, kStopping, kStale, kMissing };
const char* to_string(ComponentHealth health);

struct ComponentRow {
  std::string name;
  ComponentHealth health = ComponentHealth::kMissing;
  std::string detail;
  double age_s = 0.0;  // since the last heartbeat
  double cpu_percent = 0.0;
  std::uint64_t rss_bytes = 0;
  std::uint64_t uptime_ms = 0;
  std::vector<std::pair<std::string, std::uint64_t>> counters;
};

struct HeartbeatSample {
  std::string component;
  ComponentHealth reported = ComponentHealth::kRunning;  // one of starting|running|degraded|stopping
  std::string detail;
  double cpu_percent = 0.0;
  std::uint64_t rss_bytes = 0;
  std::uint64_t uptime_ms = 0;
  std::vector<std::pair<std::string, std::uint64_t>> counters;
};

class HealthTable {
 public:
  explicit HealthTable(MonitorOptions options) : options_(std::move(options)) {}

  /// False (and nothing kept) for a new unexpected name while max_unexpected_components are
  /// listed; forgets unexpected components silent for forget_after_s first.
  bool on_heartbeat(const HeartbeatSample& sample, std::int64_t received_ns);
  /// Every known or expected component, by name; silent ones marked stale, absent ones missing.
  std::vector<ComponentRow> rows(std::int64_t now_ns) const;
  /// True when every expected component is running (not stale, missing or degraded).
  bool all_healthy(std::int64_t now_ns) const;

 private:
  struct Entry {
    HeartbeatSample last;
    std::int64_t received_ns = 0;
  };
  bool expected(const std::string& name) const;

  MonitorOptions options_;
  std::map<std::string, Entry> entries_;
};

/// A table for the log, one line per component.
std::string format_table(const std::vector<ComponentRow>& rows);

}  // namespace mav::monitor
