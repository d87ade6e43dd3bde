#include "mav_monitor/health_table.hpp"

#include <algorithm>
#include <cstdio>

namespace mav::monitor {

MonitorOptions MonitorOptions::from_config(const config::Node& node) {
  MonitorOptions o;
  if (node.is_null()) return o;
  node.reject_unknown_keys({"report_period_s", "stale_after_s", "expect_components", "watch_sensors",
                            "max_unexpected_components", "forget_after_s"});
  o.report_period_s = node.get_double("report_period_s", o.report_period_s, {0.1, 600.0});
  o.stale_after_s = node.get_double("stale_after_s", o.stale_after_s, {0.2, 600.0});
  o.expect_components = node.get_string_list("expect_components", o.expect_components);
  o.watch_sensors = node.get_bool("watch_sensors", o.watch_sensors);
  o.max_unexpected_components =
      static_cast<int>(node.get_int("max_unexpected_components", o.max_unexpected_components, {0, 10000}));
  o.forget_after_s = node.get_double("forget_after_s", o.forget_after_s, {0.2, 86400.0});
  o.validate(node);
  return o;
}

void MonitorOptions::validate(const config::Node& node) const {
  for (const auto& name : expect_components) {
    if (name.empty()) node.fail("expect_components", "non-empty component instance names");
  }
  if (forget_after_s < stale_after_s) {
    node.fail("forget_after_s", "at least stale_after_s (" + std::to_string(stale_after_s) + " s)");
  }
}

const char* to_string(ComponentHealth health) {
  switch (health) {
    case ComponentHealth::kStarting: return "starting";
    case ComponentHealth::kRunning: return "running";
    case ComponentHealth::kDegraded: return "DEGRADED";
    case ComponentHealth::kStopping: return "stopping";
    case ComponentHealth::kStale: return "STALE";
    case ComponentHealth::kMissing: return "MISSING";
  }
  return "?";
}

bool HealthTable::expected(const std::string& name) const {
  return std::find(options_.expect_components.begin(), options_.expect_components.end(), name) !=
         options_.expect_components.end();
}

bool HealthTable::on_heartbeat(const HeartbeatSample& sample, std::int64_t received_ns) {
  auto it = entries_.find(sample.component);
  if (it == entries_.end() && !expected(sample.component)) {
    const auto forget_ns = static_cast<std::int64_t>(options_.forget_after_s * 1e9);
    int unexpected = 0;
    for (auto e = entries_.begin(); e != entries_.end();) {
      if (expected(e->first)) {
        ++e;
      } else if (received_ns - e->second.received_ns > forget_ns) {
        e = entries_.erase(e);
      } else {
        ++unexpected;
        ++e;
      }
    }
    if (unexpected >= options_.max_unexpected_components) return false;
  }
  Entry& e = entries_[sample.component];
  e.last = sample;
  e.received_ns = received_ns;
  return true;
}

std::vector<ComponentRow> HealthTable::rows(std::int64_t now_ns) const {
  std::vector<ComponentRow> out;
  for (const auto& [name, e] : entries_) {
    ComponentRow r;
    r.name = name;
    r.age_s = 1e-9 * static_cast<double>(now_ns - e.received_ns);
    r.health = r.age_s > options_.stale_after_s && e.last.reported != ComponentHealth::kStopping
                   ? ComponentHealth::kStale
                   : e.last.reported;
    r.detail = r.health == ComponentHealth::kStale ? "no heartbeat for " + std::to_string(r.age_s).substr(0, 4) + " s"
                                                   : e.last.detail;
    r.cpu_percent = e.last.cpu_percent;
    r.rss_bytes = e.last.rss_bytes;
    r.uptime_ms = e.last.uptime_ms;
    r.counters = e.last.counters;
    out.push_back(r);
  }
  for (const auto& name : options_.expect_components) {
    if (entries_.count(name) == 0) {
      ComponentRow r;
      r.name = name;
      r.health = ComponentHealth::kMissing;
      r.detail = "never seen";
      out.push_back(r);
    }
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  return out;
}

bool HealthTable::all_healthy(std::int64_t now_ns) const {
  const auto all = rows(now_ns);
  for (const auto& name : options_.expect_components) {
    auto it = std::find_if(all.begin(), all.end(), [&](const auto& r) { return r.name == name; });
    if (it == all.end() || it->health != ComponentHealth::kRunning) return false;
  }
  return true;
}

std::string format_table(const std::vector<ComponentRow>& rows) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "%-20s %-9s %6s %8s %9s  %s", "component", "state", "cpu%", "rss MB", "uptime s",
                "detail");
  out += line;
  for (const auto& r : rows) {
    std::snprintf(line, sizeof line, "\n%-20s %-9s %6.1f %8.1f %9.1f  %s", r.name.c_str(), to_string(r.health),
                  r.cpu_percent, r.rss_bytes / 1048576.0, r.uptime_ms / 1000.0, r.detail.c_str());
    out += line;
  }
  return out;
}

}  // namespace mav::monitor
