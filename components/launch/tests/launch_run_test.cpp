// `mav launch` end to end: a deploy file, a bin dir whose components are the test child, a run.
#include "mav_launch/launch_command.hpp"

#include "temp_tree.hpp"

#include <gtest/gtest.h>

#include <sstream>

using mav::launch::LaunchEnvironment;
using mav::launch::LaunchRequest;
using mav::launch::testing::TempTree;

namespace {

TEST(LaunchRun, RunsTheDeployFileWithTheStandardArguments) {
  TempTree tree;
  tree.link_executable("mav_child", MAV_LAUNCH_TEST_CHILD);
  tree.write("config/child.yaml", "{}\n");
  tree.write("config/qos/profiles.xml", "<profiles/>\n");
  tree.write("deploy/demo.yaml",
             "domain: 42\nqos: config/qos/profiles.xml\nvehicle: mav1\nhosts:\n"
             "  vehicle:\n    transport: udp\n    components:\n"
             "      - name: first\n        component: child\n        config: config/child.yaml\n"
             "        args: [--show-args]\n        env: {MAV_TEST_ENV: from_deploy}\n"
             "  base_station:\n    components:\n"
             "      - {name: second, component: child, config: config/child.yaml, args: [--lines, '2']}\n");

  LaunchRequest r;
  r.env = LaunchEnvironment{tree.root(), tree.bin()};
  r.deploy_file = (tree.root() / "deploy/demo.yaml").string();
  r.duration_s = 0.5;
  r.handle_signals = false;
  std::ostringstream out, err;
  EXPECT_EQ(mav::launch::run_launch(r, out, err), 0) << out.str() << err.str();
  const std::string o = out.str();
  const std::string root = tree.root().string();
  EXPECT_NE(o.find("[first] args: --config " + root + "/config/child.yaml --domain 42 --transport udp --qos " + root +
                   "/config/qos/profiles.xml --vehicle mav1 --host vehicle --show-args\n"),
            std::string::npos)
      << o;
  EXPECT_NE(o.find("[first] env: from_deploy\n"), std::string::npos) << o;
  EXPECT_NE(o.find("[second] line 1\n"), std::string::npos) << o;
  EXPECT_NE(o.find("[second] got SIGTERM\n"), std::string::npos) << o;
  EXPECT_NE(o.find("[launch] stopping: duration of 0.5 s elapsed\n"), std::string::npos) << o;
  EXPECT_EQ(err.str(), "");
}

}  // namespace
