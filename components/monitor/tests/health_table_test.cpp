#include <gtest/gtest.h>

#include "mav_monitor/health_table.hpp"

using namespace mav::monitor;

namespace {
constexpr std::int64_t kSecond = 1'000'000'000;

HeartbeatSample beat(const std::string& name, ComponentHealth state = ComponentHealth::kRunning) {
  HeartbeatSample s;
  s.component = name;
  s.reported = state;
  return s;
}
}  // namespace

TEST(HealthTable, ExpectedButAbsentIsMissing) {
  MonitorOptions o;
  o.expect_components = {"sensors", "direct_vo"};
  HealthTable table(o);
  table.on_heartbeat(beat("sensors"), 0);
  const auto rows = table.rows(kSecond);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].name, "direct_vo");
  EXPECT_EQ(rows[0].health, ComponentHealth::kMissing);
  EXPECT_EQ(rows[1].health, ComponentHealth::kRunning);
  EXPECT_FALSE(table.all_healthy(kSecond));
}

TEST(HealthTable, SilenceBeyondThresholdIsStale) {
  MonitorOptions o;
  o.stale_after_s = 3.0;
  o.expect_components = {"sensors"};
  HealthTable table(o);
  table.on_heartbeat(beat("sensors"), 0);
  EXPECT_TRUE(table.all_healthy(2 * kSecond));
  EXPECT_EQ(table.rows(4 * kSecond)[0].health, ComponentHealth::kStale);
  EXPECT_FALSE(table.all_healthy(4 * kSecond));
  table.on_heartbeat(beat("sensors"), 4 * kSecond);
  EXPECT_TRUE(table.all_healthy(4 * kSecond));
}

TEST(HealthTable, StoppingIsNotStaleAndDegradedIsUnhealthy) {
  MonitorOptions o;
  o.expect_components = {"a", "b"};
  HealthTable table(o);
  table.on_heartbeat(beat("a", ComponentHealth::kStopping), 0);
  table.on_heartbeat(beat("b", ComponentHealth::kDegraded), 0);
  const auto rows = table.rows(100 * kSecond);
  EXPECT_EQ(rows[0].health, ComponentHealth::kStopping);
  EXPECT_EQ(rows[1].health, ComponentHealth::kStale);
  EXPECT_NE(format_table(rows).find("STALE"), std::string::npos);
}

// Heartbeats of made-up names (a faulty peer's) cannot grow the table without end: at most
// max_unexpected_components beyond the expected ones, and those silent for forget_after_s go.
TEST(HealthTable, UnexpectedComponentsAreBoundedAndForgotten) {
  MonitorOptions o;
  o.expect_components = {"sensors"};
  o.max_unexpected_components = 2;
  o.forget_after_s = 10.0;
  HealthTable table(o);
  EXPECT_TRUE(table.on_heartbeat(beat("viewer"), 0));
  EXPECT_TRUE(table.on_heartbeat(beat("recorder"), 0));
  EXPECT_FALSE(table.on_heartbeat(beat("xyzzy"), kSecond));  // full
  EXPECT_TRUE(table.on_heartbeat(beat("viewer"), kSecond));   // known: always updated
  EXPECT_TRUE(table.on_heartbeat(beat("sensors"), kSecond));  // expected: always taken
  EXPECT_EQ(table.rows(kSecond).size(), 3u);
  // recorder silent for 11 s: forgotten, room for one new name; viewer (heard at 1 s) stays.
  EXPECT_TRUE(table.on_heartbeat(beat("xyzzy"), 11 * kSecond));
  const auto rows = table.rows(11 * kSecond);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].name, "sensors");
  EXPECT_EQ(rows[1].name, "viewer");
  EXPECT_EQ(rows[2].name, "xyzzy");
}

TEST(MonitorOptions, ValidatesRanges) {
  const auto node = mav::config::Node::from_string("report_period_s: 0\n", "monitor.yaml");
  EXPECT_THROW(MonitorOptions::from_config(node), mav::config::ConfigError);
  const auto typo = mav::config::Node::from_string("stale_after: 1\n", "monitor.yaml");
  EXPECT_THROW(MonitorOptions::from_config(typo), mav::config::ConfigError);
  const auto ok = mav::config::Node::from_string("expect_components: [sensors]\nstale_after_s: 1.5\n", "m.yaml");
  EXPECT_EQ(MonitorOptions::from_config(ok).expect_components, std::vector<std::string>{"sensors"});
}
