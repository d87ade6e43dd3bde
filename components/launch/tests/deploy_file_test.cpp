#include "mav_launch/deploy_file.hpp"

#include "mav_config/config.hpp"
#include "temp_tree.hpp"

#include <gtest/gtest.h>

#include <functional>

using mav::config::ConfigError;
using mav::launch::DeployFile;
using mav::launch::DeployPaths;
using mav::launch::RestartPolicy;
using mav::launch::testing::TempTree;

namespace {

/// A tree with two built components (sensors, planner), their configs and a QoS file.
class DeployFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    tree.add_executable("mav");  // the tool itself is not a component
    tree.add_executable("mav_sensors");
    tree.add_executable("mav_planner");
    tree.write("bin/mav_notexec", "not executable\n");
    tree.write("config/sensors/euroc.yaml", "rate_hz: 20\n");
    tree.write("config/planner/default.yaml", "horizon_m: 10\n");
    tree.write("config/qos/profiles.xml", "<profiles/>\n");
  }

  DeployFile load(const std::string& yaml) {
    tree.write("deploy/x.yaml", yaml);
    return mav::launch::load_deploy_file(tree.root() / "deploy/x.yaml", DeployPaths{tree.root(), tree.bin()},
                                         "deploy/x.yaml");
  }

  /// The ConfigError message of loading `yaml`, or "" when it loads.
  std::string error_of(const std::string& yaml) {
    try {
      load(yaml);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  }

  /// A one-host file whose only component entry has `extra` added (a "key: value" line).
  static std::string one_component(const std::string& extra) {
    return "hosts:\n  vehicle:\n    components:\n      - name: sensors\n        component: sensors\n"
           "        config: config/sensors/euroc.yaml\n" +
           (extra.empty() ? std::string() : "        " + extra + "\n");
  }

  TempTree tree;
};

const char* kFull = R"(# deploy/all_in_one.yaml
domain: 42
transport: shm
qos: config/qos/profiles.xml
vehicle: mav1
hosts:
  vehicle:
    transport: udp
    components:
      - name: sensors
        component: sensors
        config: config/sensors/euroc.yaml
        restart: on-failure
        max_restarts: 3
        backoff_s: 0.25
        backoff_max_s: 2
        args: ["--rate", "1.0"]
        env: {MAV_LOG: debug, N: 3}
  base_station:
    components:
      - name: planner_a
        component: planner
        config: config/planner/default.yaml
)";

TEST_F(DeployFileTest, ParsesEveryKey) {
  const DeployFile d = load(kFull);
  EXPECT_EQ(d.file, "deploy/x.yaml");
  EXPECT_EQ(d.domain, 42);
  EXPECT_EQ(d.transport, "shm");
  EXPECT_EQ(d.qos, tree.root() / "config/qos/profiles.xml");
  EXPECT_EQ(d.vehicle, "mav1");
  ASSERT_EQ(d.hosts.size(), 2u);

  const auto& vehicle = d.hosts[0];
  EXPECT_EQ(vehicle.name, "vehicle");
  EXPECT_EQ(vehicle.transport, "udp");
  ASSERT_EQ(vehicle.components.size(), 1u);
  const auto& s = vehicle.components[0];
  EXPECT_EQ(s.name, "sensors");
  EXPECT_EQ(s.component, "sensors");
  EXPECT_EQ(s.executable, tree.bin() / "mav_sensors");
  EXPECT_EQ(s.config, tree.root() / "config/sensors/euroc.yaml");
  EXPECT_TRUE(s.config.is_absolute());
  EXPECT_EQ(s.restart.policy, RestartPolicy::on_failure);
  EXPECT_EQ(s.restart.max_restarts, 3);
  EXPECT_DOUBLE_EQ(s.restart.backoff_s, 0.25);
  EXPECT_DOUBLE_EQ(s.restart.backoff_max_s, 2.0);
  EXPECT_EQ(s.args, (std::vector<std::string>{"--rate", "1.0"}));
  using Env = std::vector<std::pair<std::string, std::string>>;
  EXPECT_EQ(s.env, (Env{{"MAV_LOG", "debug"}, {"N", "3"}}));
  EXPECT_EQ(s.key, "hosts.vehicle.components[0]");

  const auto& base = d.hosts[1];
  EXPECT_EQ(base.name, "base_station");
  EXPECT_EQ(base.transport, "shm");  // the file default
  EXPECT_EQ(base.components[0].name, "planner_a");
  EXPECT_EQ(base.components[0].executable, tree.bin() / "mav_planner");
}

TEST_F(DeployFileTest, Defaults) {
  const DeployFile d = load("hosts:\n  h:\n    components:\n      - component: sensors\n"
                            "        config: " + (tree.root() / "config/sensors/euroc.yaml").string() + "\n");
  EXPECT_EQ(d.domain, 0);
  EXPECT_EQ(d.transport, "shm");
  EXPECT_TRUE(d.qos.empty());
  EXPECT_EQ(d.vehicle, "mav1");
  const auto& c = d.hosts.at(0).components.at(0);
  EXPECT_EQ(c.name, "sensors");  // the component kind when no name is given
  EXPECT_EQ(c.config, tree.root() / "config/sensors/euroc.yaml");  // absolute stays as is
  EXPECT_EQ(c.restart.policy, RestartPolicy::never);
  EXPECT_EQ(c.restart.max_restarts, 5);
  EXPECT_DOUBLE_EQ(c.restart.backoff_s, 0.5);
  EXPECT_DOUBLE_EQ(c.restart.backoff_max_s, 8.0);
  EXPECT_TRUE(c.args.empty());
  EXPECT_TRUE(c.env.empty());
  EXPECT_EQ(mav::launch::to_string(RestartPolicy::on_failure), "on-failure");
}

TEST_F(DeployFileTest, BadRestartPolicyNamesFileAndKeyPath) {
  EXPECT_EQ(error_of(one_component("restart: sometimes")),
            "deploy/x.yaml: key 'hosts.vehicle.components[0].restart': expected one of never|on-failure|always, "
            "got 'sometimes'");
}

TEST_F(DeployFileTest, UnknownKeysAreTypos) {
  EXPECT_NE(error_of("domian: 3\n" + one_component("")).find("deploy/x.yaml: key 'domian': expected a known key"),
            std::string::npos);
  EXPECT_NE(error_of(one_component("confg: x")).find("key 'hosts.vehicle.components[0].confg'"), std::string::npos);
  EXPECT_NE(error_of("hosts:\n  vehicle:\n    transprt: udp\n    components: []\n").find("key 'hosts.vehicle.transprt'"),
            std::string::npos);
}

TEST_F(DeployFileTest, RangesAndEnums) {
  EXPECT_EQ(error_of("domain: 231\n" + one_component("")),
            "deploy/x.yaml: key 'domain': expected an integer in [0, 230], got 231");
  EXPECT_EQ(error_of("transport: carrier_pigeon\n" + one_component("")),
            "deploy/x.yaml: key 'transport': expected one of shm|udp|tcp|lossy-udp, got 'carrier_pigeon'");
  EXPECT_NE(error_of("hosts:\n  vehicle:\n    transport: ip\n    components: []\n")
                .find("key 'hosts.vehicle.transport': expected one of shm|udp|tcp|lossy-udp"),
            std::string::npos);
  EXPECT_NE(error_of(one_component("max_restarts: 1001")).find("key 'hosts.vehicle.components[0].max_restarts'"),
            std::string::npos);
  EXPECT_NE(error_of(one_component("backoff_s: -1")).find("key 'hosts.vehicle.components[0].backoff_s'"),
            std::string::npos);
  EXPECT_EQ(error_of(one_component("backoff_s: 4\n        backoff_max_s: 2")),
            "deploy/x.yaml: key 'hosts.vehicle.components[0].backoff_max_s': expected a number >= backoff_s (4), got 2");
  EXPECT_NE(error_of("vehicle: 1st\n" + one_component("")).find("key 'vehicle'"), std::string::npos);
  EXPECT_NE(error_of("vehicle: mav/1\n" + one_component("")).find("key 'vehicle'"), std::string::npos);
}

TEST_F(DeployFileTest, DuplicateInstanceNames) {
  const std::string msg = error_of(
      "hosts:\n"
      "  vehicle:\n    components:\n      - {name: s, component: sensors, config: config/sensors/euroc.yaml}\n"
      "  base:\n    components:\n      - {name: s, component: planner, config: config/planner/default.yaml}\n");
  EXPECT_EQ(msg, "deploy/x.yaml: key 'hosts.base.components[0].name': expected a unique instance name (already "
                 "used by hosts.vehicle.components[0]), got 's'");
  // Two entries of the same component without names collide on the default name too.
  EXPECT_NE(error_of("hosts:\n  h:\n    components:\n"
                     "      - {component: sensors, config: config/sensors/euroc.yaml}\n"
                     "      - {component: sensors, config: config/sensors/euroc.yaml}\n")
                .find("key 'hosts.h.components[1].name': expected a unique instance name"),
            std::string::npos);
}

TEST_F(DeployFileTest, InstanceNameRules) {
  EXPECT_NE(error_of(one_component("").replace(one_component("").find("name: sensors"), 13, "name: launch"))
                .find("key 'hosts.vehicle.components[0].name': expected a name other than 'launch'"),
            std::string::npos);
  EXPECT_NE(error_of(one_component("").replace(one_component("").find("name: sensors"), 13, "name: 'a b'"))
                .find("key 'hosts.vehicle.components[0].name'"),
            std::string::npos);
}

TEST_F(DeployFileTest, MissingFilesNameTheKey) {
  const std::string msg = error_of("hosts:\n  vehicle:\n    components:\n"
                                   "      - {name: s, component: sensors, config: config/sensors/nope.yaml}\n");
  EXPECT_NE(msg.find("deploy/x.yaml: key 'hosts.vehicle.components[0].config': expected an existing file"),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find("got 'config/sensors/nope.yaml', which does not exist"), std::string::npos) << msg;
  EXPECT_NE(error_of("qos: config/qos/none.xml\n" + one_component("")).find("key 'qos': expected an existing file"),
            std::string::npos);
  EXPECT_NE(error_of("hosts:\n  vehicle:\n    components:\n      - {name: s, component: sensors}\n")
                .find("key 'hosts.vehicle.components[0].config': expected a string (required key is missing)"),
            std::string::npos);
}

TEST_F(DeployFileTest, UnknownComponentListsTheBuiltOnes) {
  const std::string msg = error_of("hosts:\n  vehicle:\n    components:\n"
                                   "      - {name: s, component: sensorz, config: config/sensors/euroc.yaml}\n");
  EXPECT_NE(msg.find("deploy/x.yaml: key 'hosts.vehicle.components[0].component': expected one of the built "
                     "components planner|sensors (no executable mav_sensorz in "),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find("got 'sensorz'"), std::string::npos) << msg;
  // A path instead of a name could reach outside the bin directory.
  EXPECT_NE(error_of("hosts:\n  vehicle:\n    components:\n"
                     "      - {name: s, component: ../sensors, config: config/sensors/euroc.yaml}\n")
                .find("key 'hosts.vehicle.components[0].component': expected a component name"),
            std::string::npos);
  EXPECT_NE(error_of("hosts:\n  vehicle:\n    components:\n      - {name: s, config: config/sensors/euroc.yaml}\n")
                .find("key 'hosts.vehicle.components[0].component': expected a string (required key is missing)"),
            std::string::npos);
}

TEST_F(DeployFileTest, StructureErrors) {
  EXPECT_EQ(error_of("domain: 1\n"),
            "deploy/x.yaml: key 'hosts': expected a mapping of host names to their components (required key is "
            "missing)");
  EXPECT_NE(error_of("hosts: [a, b]\n").find("key 'hosts': expected a non-empty mapping"), std::string::npos);
  EXPECT_NE(error_of("hosts:\n  vehicle:\n").find("key 'hosts.vehicle': expected a mapping with 'components'"),
            std::string::npos);
  EXPECT_NE(error_of("hosts:\n  vehicle: {transport: udp}\n").find("key 'hosts.vehicle.components'"),
            std::string::npos);
  EXPECT_NE(error_of("hosts:\n  vehicle:\n    components: []\n")
                .find("key 'hosts.vehicle.components': expected a non-empty list of components"),
            std::string::npos);
  EXPECT_NE(error_of("hosts:\n  vehicle:\n    components: [sensors]\n")
                .find("key 'hosts.vehicle.components[0]': expected a mapping with name, component and config, got "
                      "'sensors'"),
            std::string::npos);
  EXPECT_NE(error_of(one_component("args: --rate")).find("key 'hosts.vehicle.components[0].args': expected a list"),
            std::string::npos);
  EXPECT_NE(error_of(one_component("env: [A]")).find("key 'hosts.vehicle.components[0].env': expected a mapping"),
            std::string::npos);
  EXPECT_NE(error_of(one_component("env: {'BAD NAME': 1}")).find("key 'hosts.vehicle.components[0].env.BAD NAME'"),
            std::string::npos);
}

TEST_F(DeployFileTest, UnreadableOrMalformedFile) {
  EXPECT_NE(error_of("hosts: [1, 2\n").find("deploy/x.yaml: key 'line "), std::string::npos);
  try {
    mav::launch::load_deploy_file(tree.root() / "deploy/none.yaml", DeployPaths{tree.root(), tree.bin()},
                                  "deploy/none.yaml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("deploy/none.yaml"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("cannot open it"), std::string::npos);
  }
}

TEST_F(DeployFileTest, AvailableComponentsAreExecutableMavUnderscoreFiles) {
  std::filesystem::create_directories(tree.bin() / "mav_dir");
  EXPECT_EQ(mav::launch::available_components(tree.bin()), (std::vector<std::string>{"planner", "sensors"}));
  EXPECT_TRUE(mav::launch::available_components(tree.root() / "no_such_dir").empty());
}

TEST_F(DeployFileTest, LinkOfLossyHosts) {
  // A file-wide link reaches every lossy-udp host; a host's own link replaces it; canonical form.
  const DeployFile d = load(
      "transport: lossy-udp\nlink: 'delay_ms=20, loss=10'\nhosts:\n"
      "  vehicle:\n    components:\n      - {name: sensors, component: sensors, config: config/sensors/euroc.yaml}\n"
      "  base_station:\n    link: 'loss=5,burst=3'\n    components:\n"
      "      - {name: planner, component: planner, config: config/planner/default.yaml}\n"
      "  sim:\n    link: 'off'\n    components:\n"
      "      - {name: sim_planner, component: planner, config: config/planner/default.yaml}\n");
  EXPECT_EQ(d.link, "loss=10,delay_ms=20");
  ASSERT_EQ(d.hosts.size(), 3u);
  EXPECT_EQ(d.hosts[0].transport, "lossy-udp");
  EXPECT_EQ(d.hosts[0].link, "loss=10,delay_ms=20");
  EXPECT_EQ(d.hosts[1].link, "loss=5,burst=3");
  EXPECT_EQ(d.hosts[2].link, "");
  // Without any link, lossy-udp is plain udp with the host's participant ids.
  EXPECT_EQ(load("transport: lossy-udp\n" + one_component("")).hosts[0].link, "");
}

TEST_F(DeployFileTest, BadLinksNameTheKeyAndTheAllowedForms) {
  const std::string bad = error_of("transport: lossy-udp\nlink: loss=200\n" + one_component(""));
  EXPECT_EQ(bad.rfind("deploy/x.yaml: key 'link': expected 'off' or comma-separated key=value items, any subset: "
                      "loss=[0, 100] percent", 0),
            0u)
      << bad;
  EXPECT_NE(bad.find(", got 'loss=200' (loss=200 is outside [0, 100])"), std::string::npos) << bad;
  EXPECT_NE(error_of("transport: lossy-udp\n" + std::string("hosts:\n  vehicle:\n    link: lag=3\n    components:\n"
                                                             "      - {name: s, component: sensors, config: "
                                                             "config/sensors/euroc.yaml}\n"))
                .find("key 'hosts.vehicle.link': expected 'off' or"),
            std::string::npos);
  // A link needs the transport that emulates it.
  EXPECT_EQ(error_of("link: loss=10\n" + one_component("")),
            "deploy/x.yaml: key 'link': expected a link only with some host on transport: lossy-udp (the link "
            "emulation runs in that transport), got 'loss=10' with no lossy-udp host");
  EXPECT_EQ(error_of("hosts:\n  vehicle:\n    transport: udp\n    link: loss=10\n    components:\n"
                     "      - {name: s, component: sensors, config: config/sensors/euroc.yaml}\n"),
            "deploy/x.yaml: key 'hosts.vehicle.link': expected no link on a host whose transport is not lossy-udp "
            "(the link emulation runs in that transport), got 'loss=10' with transport udp");
  // lossy-udp tells the ends of the link apart by host name.
  EXPECT_EQ(error_of("transport: lossy-udp\nhosts:\n  groundstation:\n    components:\n"
                     "      - {name: s, component: sensors, config: config/sensors/euroc.yaml}\n"),
            "deploy/x.yaml: key 'hosts.groundstation': expected a host named sim|vehicle|base_station (lossy-udp "
            "tells the two ends of the radio link apart by host name), got 'groundstation'");
}

}  // namespace

TEST_F(DeployFileTest, SecurityDirectoryNeedsAFolderPerHost) {
  const std::string two_hosts = one_component("") +
                                "  base_station:\n    components:\n      - component: planner\n"
                                "        config: config/planner/default.yaml\n";
  EXPECT_TRUE(load(two_hosts).security.empty());  // security off by default
  tree.write("secure/vehicle/cert.pem", "x\n");
  tree.write("secure/base_station/cert.pem", "x\n");
  EXPECT_EQ(load("security: secure\n" + two_hosts).security, tree.root() / "secure");
  EXPECT_EQ(load("security: " + (tree.root() / "secure").string() + "\n" + two_hosts).security, tree.root() / "secure");

  EXPECT_NE(error_of("security: nowhere\n" + two_hosts)
                .find("deploy/x.yaml: key 'security': expected an existing directory made by `mav security init` "
                      "(relative paths are resolved against " + tree.root().string() + "), got 'nowhere', which is "
                      "not a directory"),
            std::string::npos)
      << error_of("security: nowhere\n" + two_hosts);
  std::filesystem::remove_all(tree.root() / "secure/base_station");
  EXPECT_NE(error_of("security: secure\n" + two_hosts).find("got 'secure' without 'base_station/'"), std::string::npos)
      << error_of("security: secure\n" + two_hosts);
}
