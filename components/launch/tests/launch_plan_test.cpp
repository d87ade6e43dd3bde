#include "mav_launch/launch_plan.hpp"

#include "mav_config/config.hpp"

#include <gtest/gtest.h>

#include <algorithm>

using mav::config::ConfigError;
using mav::launch::ComponentSpec;
using mav::launch::DeployFile;
using mav::launch::HostSpec;
using mav::launch::LaunchOverrides;
using mav::launch::ProcessSpec;

namespace {

ComponentSpec component(const std::string& name, std::vector<std::string> args = {}) {
  ComponentSpec c;
  c.name = name;
  c.component = name;
  c.executable = "/repo/build/bin/mav_" + name;
  c.config = "/repo/config/" + name + ".yaml";
  c.args = std::move(args);
  return c;
}

DeployFile two_hosts() {
  DeployFile d;
  d.file = "deploy/two.yaml";
  d.domain = 42;
  d.transport = "shm";
  d.qos = "/repo/config/qos/profiles.xml";
  d.vehicle = "mav1";
  d.hosts.push_back(HostSpec{"vehicle", "udp", {component("sensors", {"--rate", "1.0"}), component("control")}, ""});
  d.hosts.push_back(HostSpec{"base_station", "shm", {component("planner")}, ""});
  return d;
}

TEST(LaunchPlan, StandardArgumentsThenExtraOnes) {
  const auto plan = mav::launch::plan_launch(two_hosts(), {}, {});
  ASSERT_EQ(plan.size(), 3u);
  EXPECT_EQ(plan[0].name, "sensors");
  EXPECT_EQ(plan[0].argv,
            (std::vector<std::string>{"/repo/build/bin/mav_sensors", "--config", "/repo/config/sensors.yaml",
                                      "--domain", "42", "--transport", "udp", "--qos",
                                      "/repo/config/qos/profiles.xml", "--vehicle", "mav1", "--host", "vehicle",
                                      "--rate", "1.0"}));
  EXPECT_EQ(plan[2].name, "planner");
  EXPECT_EQ(plan[2].argv[6], "shm");  // that host's transport
}

TEST(LaunchPlan, NoQosKeyMeansNoQosArgument) {
  DeployFile d = two_hosts();
  d.qos.clear();
  const auto plan = mav::launch::plan_launch(d, {"base_station"}, {});
  ASSERT_EQ(plan.size(), 1u);
  EXPECT_EQ(plan[0].argv, (std::vector<std::string>{"/repo/build/bin/mav_planner", "--config",
                                                    "/repo/config/planner.yaml", "--domain", "42", "--transport",
                                                    "shm", "--vehicle", "mav1", "--host", "base_station"}));
}

TEST(LaunchPlan, SecurityGoesToEveryComponent) {
  DeployFile d = two_hosts();
  d.security = "/repo/secure";
  for (const auto& p : mav::launch::plan_launch(d, {}, {})) {
    const auto at = std::find(p.argv.begin(), p.argv.end(), "--security");
    ASSERT_NE(at, p.argv.end()) << p.name;
    ASSERT_NE(at + 1, p.argv.end());
    EXPECT_EQ(*(at + 1), "/repo/secure");
    // Right after --host (and --link): the component's own extra args stay last.
    EXPECT_EQ(*(at - 2), "--host") << p.name;
  }
  d.security.clear();
  for (const auto& p : mav::launch::plan_launch(d, {}, {})) {
    EXPECT_EQ(std::find(p.argv.begin(), p.argv.end(), "--security"), p.argv.end()) << p.name;
  }
}

TEST(LaunchPlan, HostSelection) {
  const auto plan = mav::launch::plan_launch(two_hosts(), {"vehicle"}, {});
  ASSERT_EQ(plan.size(), 2u);
  EXPECT_EQ(plan[1].name, "control");
  EXPECT_EQ(mav::launch::plan_launch(two_hosts(), {"base_station", "vehicle"}, {}).size(), 3u);
  try {
    mav::launch::plan_launch(two_hosts(), {"groundstation"}, {});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "deploy/two.yaml: key 'hosts': expected a host of this file (one of vehicle|base_station), got "
                 "'groundstation'");
  }
}

TEST(LaunchPlan, OverridesWin) {
  LaunchOverrides o;
  o.domain = 7;
  o.transport = "tcp";
  o.vehicle = "mav2";
  const auto plan = mav::launch::plan_launch(two_hosts(), {}, o);
  for (const auto& p : plan) {
    EXPECT_EQ(p.argv[4], "7");
    EXPECT_EQ(p.argv[6], "tcp");  // over the host's own transport too
    EXPECT_EQ(p.argv[10], "mav2");
  }
}

TEST(LaunchPlan, BadOverridesAreRefusedLikeTheFile) {
  auto error_of = [](LaunchOverrides o) {
    try {
      mav::launch::validate_overrides(o);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error_of({231, {}, {}, {}}), "command line: key '--domain': expected an integer in [0, 230], got 231");
  EXPECT_EQ(error_of({{}, "ip", {}, {}}),
            "command line: key '--transport': expected one of shm|udp|tcp|lossy-udp, got 'ip'");
  EXPECT_NE(error_of({{}, {}, "a b", {}}).find("key '--vehicle'"), std::string::npos);
  EXPECT_EQ(error_of({0, "shm", "mav_2", {}}), "");
  const std::string bad_link = error_of({{}, {}, {}, "loss=10,delay=5"});
  EXPECT_EQ(bad_link.rfind("command line: key '--link': expected 'off' or comma-separated key=value items", 0), 0u)
      << bad_link;
  EXPECT_NE(bad_link.find(", got 'loss=10,delay=5' (unknown key 'delay')"), std::string::npos) << bad_link;
  EXPECT_EQ(error_of({{}, "shm", {}, "loss=10"}),
            "command line: key '--link': expected --transport lossy-udp or no --transport (a link runs every host on "
            "lossy-udp), got 'loss=10' with --transport shm");
  EXPECT_EQ(error_of({{}, "shm", {}, "off"}), "");
  EXPECT_EQ(error_of({{}, "lossy-udp", {}, "loss=10"}), "");
}

TEST(LaunchPlan, LinkSwitchesEveryHostToLossyUdp) {
  LaunchOverrides o;
  o.link = "delay_ms=20,loss=10";
  const auto plan = mav::launch::plan_launch(two_hosts(), {}, o);
  ASSERT_EQ(plan.size(), 3u);
  for (const auto& p : plan) {
    EXPECT_EQ(p.argv[6], "lossy-udp");
    ASSERT_EQ(p.argv.size() >= 15, true);
    EXPECT_EQ(p.argv[13], "--link");
    EXPECT_EQ(p.argv[14], "loss=10,delay_ms=20");  // canonical form
  }
  EXPECT_EQ(plan[2].argv[12], "base_station");

  // The file's link of a lossy-udp host, and --link off, which keeps lossy-udp but emulates nothing.
  DeployFile d = two_hosts();
  d.hosts[0].transport = "lossy-udp";
  d.hosts[0].link = "loss=5";
  auto from_file = mav::launch::plan_launch(d, {"vehicle"}, {});
  EXPECT_EQ(from_file[0].argv[6], "lossy-udp");
  EXPECT_EQ(from_file[0].argv[14], "loss=5");
  o.link = "off";
  from_file = mav::launch::plan_launch(d, {"vehicle"}, o);
  EXPECT_EQ(from_file[0].argv[6], "lossy-udp");
  EXPECT_EQ(std::count(from_file[0].argv.begin(), from_file[0].argv.end(), "--link"), 0);
  // Another --transport wins over the file's lossy-udp, and the file's link goes with it.
  LaunchOverrides udp;
  udp.transport = "udp";
  from_file = mav::launch::plan_launch(d, {"vehicle"}, udp);
  EXPECT_EQ(from_file[0].argv[6], "udp");
  EXPECT_EQ(std::count(from_file[0].argv.begin(), from_file[0].argv.end(), "--link"), 0);

  // A host lossy-udp cannot place is refused, naming it.
  d.hosts[1].name = "groundstation";
  try {
    mav::launch::plan_launch(d, {}, LaunchOverrides{{}, "lossy-udp", {}, {}});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "deploy/two.yaml: key 'hosts.groundstation': expected a host named "
                           "sim|vehicle|base_station to run on lossy-udp (it tells the two ends of the radio link "
                           "apart by host name), got 'groundstation'");
  }
}

TEST(LaunchPlan, ShellQuoting) {
  EXPECT_EQ(mav::launch::shell_quote("/repo/build/bin/mav_x"), "/repo/build/bin/mav_x");
  EXPECT_EQ(mav::launch::shell_quote("--rate=1.0"), "--rate=1.0");
  EXPECT_EQ(mav::launch::shell_quote(""), "''");
  EXPECT_EQ(mav::launch::shell_quote("a b"), "'a b'");
  EXPECT_EQ(mav::launch::shell_quote("it's"), "'it'\\''s'");
  EXPECT_EQ(mav::launch::shell_quote("$HOME"), "'$HOME'");

  ProcessSpec p{"x", {"/bin/mav_x", "--name", "two words"}, {{"MAV_LOG", "debug level"}}, {}, ""};
  EXPECT_EQ(mav::launch::command_line(p), "env 'MAV_LOG=debug level' /bin/mav_x --name 'two words'");
  p.env.clear();
  EXPECT_EQ(mav::launch::command_line(p), "/bin/mav_x --name 'two words'");
}

}  // namespace
