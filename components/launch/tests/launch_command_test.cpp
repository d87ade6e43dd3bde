#include "mav_launch/launch_command.hpp"

#include "temp_tree.hpp"

#include <CLI/CLI.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

using mav::launch::LaunchEnvironment;
using mav::launch::LaunchRequest;
using mav::launch::testing::TempTree;

namespace {

class LaunchCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    tree.add_executable("mav_sensors");
    tree.add_executable("mav_planner");
    tree.write("config/sensors/euroc.yaml", "{}\n");
    tree.write("config/planner/my planner.yaml", "{}\n");
    tree.write("config/qos/profiles.xml", "<profiles/>\n");
    tree.write("deploy/two.yaml",
               "domain: 42\nqos: config/qos/profiles.xml\nvehicle: mav1\nhosts:\n"
               "  vehicle:\n    transport: udp\n    components:\n"
               "      - name: sensors\n        component: sensors\n        config: config/sensors/euroc.yaml\n"
               "        args: [\"--rate\", \"1.0\"]\n        env: {MAV_LOG: debug}\n"
               "  base_station:\n    components:\n"
               "      - {name: planner, component: planner, config: 'config/planner/my planner.yaml'}\n");
  }

  LaunchRequest request(const std::string& deploy) const {
    LaunchRequest r;
    r.env = LaunchEnvironment{tree.root(), tree.bin()};
    r.deploy_file = deploy;
    r.dry_run = true;
    r.handle_signals = false;
    return r;
  }

  int run(const LaunchRequest& r) {
    out.str("");
    err.str("");
    return mav::launch::run_launch(r, out, err);
  }

  TempTree tree;
  std::ostringstream out, err;
};

TEST_F(LaunchCommandTest, DryRunPrintsOneQuotedCommandPerComponent) {
  // A path relative to the repo root works from any working directory.
  ASSERT_EQ(run(request("deploy/two.yaml")), 0) << err.str();
  const std::string r = tree.root().string();
  EXPECT_EQ(out.str(),
            "env MAV_LOG=debug " + r + "/bin/mav_sensors --config " + r + "/config/sensors/euroc.yaml --domain 42"
            " --transport udp --qos " + r + "/config/qos/profiles.xml --vehicle mav1 --host vehicle --rate 1.0\n" +
            r + "/bin/mav_planner --config '" + r + "/config/planner/my planner.yaml' --domain 42"
            " --transport shm --qos " + r + "/config/qos/profiles.xml --vehicle mav1 --host base_station\n");
  EXPECT_EQ(err.str(), "");
}

TEST_F(LaunchCommandTest, HostsAndOverrides) {
  LaunchRequest r = request((tree.root() / "deploy/two.yaml").string());
  r.hosts = {"base_station"};
  r.overrides.domain = 3;
  r.overrides.transport = "tcp";
  r.overrides.vehicle = "mav7";
  ASSERT_EQ(run(r), 0) << err.str();
  EXPECT_EQ(out.str().find("mav_sensors"), std::string::npos);
  EXPECT_NE(out.str().find("--domain 3 --transport tcp --qos"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("--vehicle mav7 --host base_station\n"), std::string::npos) << out.str();
}

TEST_F(LaunchCommandTest, ErrorsExitTwoWithOneLine) {
  LaunchRequest r = request("deploy/two.yaml");
  r.hosts = {"mars"};
  EXPECT_EQ(run(r), 2);
  EXPECT_EQ(err.str(), "deploy/two.yaml: key 'hosts': expected a host of this file (one of vehicle|base_station), "
                       "got 'mars'\n");
  EXPECT_EQ(out.str(), "");

  tree.write("deploy/bad.yaml", "hosts:\n  v:\n    components:\n"
                                "      - {name: x, component: lidar, config: config/sensors/euroc.yaml}\n");
  EXPECT_EQ(run(request("deploy/bad.yaml")), 2);
  EXPECT_EQ(err.str().rfind("deploy/bad.yaml: key 'hosts.v.components[0].component': expected one of the built "
                            "components planner|sensors", 0),
            0u)
      << err.str();
  const std::string one_error = err.str();
  EXPECT_EQ(std::count(one_error.begin(), one_error.end(), '\n'), 1);

  EXPECT_EQ(run(request("deploy/missing.yaml")), 2);
  EXPECT_NE(err.str().find("deploy/missing.yaml"), std::string::npos);

  r = request("deploy/two.yaml");
  r.overrides.transport = "serial";
  EXPECT_EQ(run(r), 2);
  EXPECT_EQ(err.str(), "command line: key '--transport': expected one of shm|udp|tcp|lossy-udp, got 'serial'\n");

  r = request("deploy/two.yaml");
  r.overrides.link = "loss=ten";
  EXPECT_EQ(run(r), 2);
  EXPECT_NE(err.str().find("command line: key '--link': expected 'off' or"), std::string::npos) << err.str();
  EXPECT_NE(err.str().find("got 'loss=ten' (loss='ten' is not a number)\n"), std::string::npos) << err.str();

  r = request("deploy/two.yaml");
  r.duration_s = 0;
  EXPECT_EQ(run(r), 2);
  EXPECT_NE(err.str().find("key '--duration'"), std::string::npos);
}

TEST_F(LaunchCommandTest, SubcommandParsesItsOptions) {
  CLI::App app("mav");
  mav::launch::register_launch_command(app, LaunchEnvironment{tree.root(), tree.bin()});
  // The real deploy file exists; a bad host makes the callback fail with exit status 2.
  const std::string file = (tree.root() / "deploy/two.yaml").string();
  testing::internal::CaptureStderr();
  try {
    app.parse("launch " + file + " --host nowhere --dry-run", false);
    FAIL() << "no error";
  } catch (const CLI::ParseError& e) {
    EXPECT_EQ(app.exit(e), 2);
  }
  EXPECT_NE(testing::internal::GetCapturedStderr().find("got 'nowhere'"), std::string::npos);

  CLI::App ok("mav");
  mav::launch::register_launch_command(ok, LaunchEnvironment{tree.root(), tree.bin()});
  testing::internal::CaptureStdout();
  ok.parse("launch " + file + " --host vehicle --domain 9 --transport tcp --dry-run", false);
  const std::string printed = testing::internal::GetCapturedStdout();
  EXPECT_NE(printed.find("mav_sensors --config"), std::string::npos) << printed;
  EXPECT_NE(printed.find("--domain 9 --transport tcp"), std::string::npos) << printed;
  EXPECT_EQ(printed.find("mav_planner"), std::string::npos) << printed;

  CLI::App linked("mav");
  mav::launch::register_launch_command(linked, LaunchEnvironment{tree.root(), tree.bin()});
  testing::internal::CaptureStdout();
  linked.parse("launch " + file + " --link loss=10,delay_ms=20 --dry-run", false);
  const std::string with_link = testing::internal::GetCapturedStdout();
  EXPECT_NE(with_link.find("--transport lossy-udp"), std::string::npos) << with_link;
  EXPECT_NE(with_link.find("--host vehicle --link loss=10,delay_ms=20 --rate 1.0\n"), std::string::npos) << with_link;
  EXPECT_NE(with_link.find("--host base_station --link loss=10,delay_ms=20\n"), std::string::npos) << with_link;
}

}  // namespace
