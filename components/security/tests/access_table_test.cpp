// The access table, the documents made from it and the init options' validation.
#include <gtest/gtest.h>

#include "mav_config/config.hpp"
#include "mav_security/access_table.hpp"
#include "mav_security/documents.hpp"
#include "mav_security/options.hpp"

using namespace mav::security;

TEST(AccessTable, OnlyTheBaseStationPublishesTrajectories) {
  EXPECT_FALSE(may_publish("vehicle", "rt/mav1/plan/trajectory"));
  EXPECT_FALSE(may_publish("sim", "rt/mav1/plan/trajectory"));
  EXPECT_TRUE(may_publish("base_station", "rt/mav1/plan/trajectory"));
  EXPECT_TRUE(may_subscribe("vehicle", "rt/mav1/plan/trajectory"));  // the controller flies them
  EXPECT_FALSE(may_publish("intruder", "rt/mav1/plan/trajectory"));
}

TEST(AccessTable, OnlyTheVehicleCommandsAttitudes) {
  EXPECT_TRUE(may_publish("vehicle", "rt/mav1/control/attitude"));
  EXPECT_FALSE(may_publish("base_station", "rt/mav1/control/attitude"));
  EXPECT_FALSE(may_publish("sim", "rt/mav1/control/attitude"));
  EXPECT_TRUE(may_subscribe("sim", "rt/mav1/control/attitude"));
}

TEST(AccessTable, StateAndTruthComeFromTheirOwners) {
  EXPECT_TRUE(may_publish("vehicle", "rt/mav1/state"));
  EXPECT_FALSE(may_publish("base_station", "rt/mav1/state"));
  EXPECT_TRUE(may_publish("sim", "rt/clock"));
  EXPECT_FALSE(may_publish("vehicle", "rt/clock"));
  EXPECT_TRUE(may_publish("sim", "rt/mav1/sim/ground_truth"));
  EXPECT_FALSE(may_publish("vehicle", "rt/mav1/sim/ground_truth"));
  // Every host's components acknowledge lockstep steps and send heartbeats.
  for (const auto& row : host_access_table()) {
    if (row.publish.empty()) continue;  // the observer: listens only
    EXPECT_TRUE(may_publish(row.host, "rt/mav1/status")) << row.host;
    EXPECT_TRUE(may_publish(row.host, "rt/mav1/sim/step_done")) << row.host;
  }
  // The video's erasure-coded shards travel on <topic>_fec.
  EXPECT_TRUE(may_publish("vehicle", "rt/mav1/camera/front/image_raw/compressed_fec"));
  EXPECT_TRUE(may_subscribe("base_station", "rt/mav1/camera/front/image_raw/compressed_fec"));
}

// The observer (mav fly's watch, mav record on an operator's machine) reads every stream, the
// encrypted commands included, and may publish nothing at all.
TEST(AccessTable, TheObserverListensToEverythingAndPublishesNothing) {
  for (const char* t : {"rt/mav1/plan/trajectory", "rt/mav1/control/attitude", "rt/mav1/state", "rt/clock",
                        "rt/mav1/camera/front/image_raw", "rt/mav1/status", "rt/mav1/sim/ground_truth"}) {
    EXPECT_TRUE(may_subscribe("observer", t)) << t;
    EXPECT_FALSE(may_publish("observer", t)) << t;
  }
}

TEST(AccessTable, PatternsMatchAsFnmatchWithoutPathname) {
  EXPECT_TRUE(topic_matches("rt/*/camera/*", "rt/mav1/camera/front/image_raw/compressed_fec"));
  EXPECT_TRUE(topic_matches("*", "bench/x/ping"));
  EXPECT_FALSE(topic_matches("rt/*/state", "rt/mav1/state_x"));
  EXPECT_EQ(known_host_names(), "vehicle|base_station|sim|observer");
}

// Every flight stream is encrypted (AES-GCM: confidential and authenticated). The bulk streams
// were only signed until a secured flight showed Fast DDS 2.9 failing to decode signed payloads
// of reliable and asynchronous writers (camera_info, the JPEG video, the obstacle map).
TEST(AccessTable, EveryFlightStreamEncrypted) {
  for (Protection sim : {Protection::kNone, Protection::kSign, Protection::kEncrypt}) {
    for (const char* t : {"rt/mav1/camera/front/image_raw", "rt/mav1/camera/front/camera_info", "rt/mav1/vo/depth",
                          "rt/mav1/map/octomap", "rt/mav1/plan/trajectory", "rt/mav1/control/attitude",
                          "rt/mav1/state", "rt/mav1/odom", "rt/mav1/status", "rt/mav1/imu", "rt/mav1/range"}) {
      EXPECT_EQ(protection_for(t, sim).data, Protection::kEncrypt) << t;
      EXPECT_EQ(protection_for(t, sim).metadata, Protection::kEncrypt) << t;
    }
  }
  // --flight-metadata SIGN: the submessages signed, the payload still encrypted; the simulator's
  // streams keep their own choice.
  for (const char* t : {"rt/mav1/state", "rt/mav1/plan/trajectory", "rt/mav1/imu", "rt/mav1/camera/front/image_raw"}) {
    EXPECT_EQ(protection_for(t, Protection::kNone, Protection::kSign).data, Protection::kEncrypt) << t;
    EXPECT_EQ(protection_for(t, Protection::kNone, Protection::kSign).metadata, Protection::kSign) << t;
  }
  EXPECT_EQ(protection_for("rt/clock", Protection::kNone, Protection::kSign).metadata, Protection::kNone);
  EXPECT_EQ(protection_for("rt/mav1/sim/depth").topic_expression, "rt/*/sim/depth");  // before rt/*/sim/*
  EXPECT_EQ(protection_for("rt/mav1/imu").topic_expression, "*");
  EXPECT_EQ(topic_protection_rules().back().topic_expression, "*");
  EXPECT_EQ(topic_protection_rules().back().data, Protection::kEncrypt);
}

// The simulator's own streams get the protection asked for, NONE by default.
TEST(AccessTable, SimulationStreamsTakeTheirOwnProtection) {
  for (const char* t : {"rt/clock", "rt/mav1/sim/ground_truth", "rt/mav1/sim/depth", "rt/mav1/sim/step_done",
                        "rt/mav1/sim/interventions", "rt/mav1/sim/collisions"}) {
    EXPECT_EQ(protection_for(t).data, Protection::kNone) << t;
    EXPECT_EQ(protection_for(t).metadata, Protection::kNone) << t;
    EXPECT_EQ(protection_for(t, Protection::kEncrypt).data, Protection::kEncrypt) << t;
    EXPECT_EQ(protection_for(t, Protection::kEncrypt).metadata, Protection::kEncrypt) << t;
    EXPECT_EQ(protection_for(t, Protection::kSign).data, Protection::kSign) << t;
  }
}

TEST(Documents, GovernanceHasTheSchemaOrderAndEveryRule) {
  const DocumentScope scope{3, 7, 0, 1};
  const std::string xml = governance_xml(scope, Protection::kSign);
  std::size_t at = 0;
  for (const char* element :
       {"<domain_access_rules>", "<domain_rule>", "<domains>", "<min>3</min><max>7</max>",
        "<allow_unauthenticated_participants>false", "<enable_join_access_control>true",
        "<discovery_protection_kind>ENCRYPT", "<liveliness_protection_kind>ENCRYPT", "<rtps_protection_kind>SIGN",
        "<topic_access_rules>"}) {
    const auto next = xml.find(element, at);
    ASSERT_NE(next, std::string::npos) << element << " missing or out of order in\n" << xml;
    at = next;
  }
  for (const auto& rule : topic_protection_rules()) {
    const auto next = xml.find("<topic_expression>" + std::string(rule.topic_expression) + "</topic_expression>", at);
    ASSERT_NE(next, std::string::npos) << rule.topic_expression;
    at = next;
  }
}

TEST(Documents, GovernanceWritesTheSimulationStreamsProtection) {
  const DocumentScope scope{0, 230, 0, 86400};
  for (Protection sim : {Protection::kNone, Protection::kEncrypt}) {
    const std::string xml = governance_xml(scope, Protection::kNone, sim);
    const auto clock = xml.find("<topic_expression>rt/clock</topic_expression>");
    ASSERT_NE(clock, std::string::npos);
    const auto data = xml.find("<data_protection_kind>", clock);
    ASSERT_NE(data, std::string::npos);
    EXPECT_EQ(xml.substr(data + 22, to_string(sim).size() + 1), std::string(to_string(sim)) + "<") << to_string(sim);
    const auto state = xml.find("<topic_expression>rt/*/state</topic_expression>");
    ASSERT_NE(state, std::string::npos);
    EXPECT_EQ(xml.substr(xml.find("<data_protection_kind>", state) + 22, 8), "ENCRYPT<");
  }
}

TEST(Documents, PermissionsGrantTheHostsPatternsAndDenyTheRest) {
  const DocumentScope scope{0, 230, 0, 86400};
  const std::string xml = permissions_xml(*find_host_access("vehicle"), "CN=mav vehicle,O=mav", scope);
  EXPECT_NE(xml.find("<subject_name>CN=mav vehicle,O=mav</subject_name>"), std::string::npos);
  EXPECT_NE(xml.find("<not_before>1970-01-01T00:00:00</not_before>"), std::string::npos);
  EXPECT_NE(xml.find("<not_after>1970-01-02T00:00:00</not_after>"), std::string::npos);
  EXPECT_NE(xml.find("<default>DENY</default>"), std::string::npos);
  const auto publish = xml.find("<publish>"), subscribe = xml.find("<subscribe>");
  ASSERT_NE(publish, std::string::npos);
  ASSERT_NE(subscribe, std::string::npos);
  const auto trajectory = xml.find("<topic>rt/*/plan/trajectory</topic>");
  ASSERT_NE(trajectory, std::string::npos);
  EXPECT_GT(trajectory, subscribe);  // subscribed, never published
  EXPECT_NE(xml.find("<topic>rt/*/control/attitude</topic>", publish), std::string::npos);
}

namespace {

std::string validation_error(const SecurityInitOptions& o) {
  try {
    o.validate();
  } catch (const mav::config::ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Options, DefaultsAreValid) {
  SecurityInitOptions o;
  o.out_dir = "/tmp/x";
  EXPECT_EQ(validation_error(o), "");
  EXPECT_EQ(o.hosts, (std::vector<std::string>{"vehicle", "base_station", "sim", "observer"}));
  EXPECT_EQ(o.validity_days, 365);
  EXPECT_EQ(o.domain_max, 230);
}

TEST(Options, BadValuesNameTheKeyAndTheAllowedValues) {
  SecurityInitOptions o;
  o.out_dir = "/tmp/x";
  auto with = [&](auto change) {
    SecurityInitOptions c = o;
    change(c);
    return validation_error(c);
  };
  EXPECT_NE(with([](auto& c) { c.out_dir.clear(); }).find("key 'out_dir'"), std::string::npos);
  const std::string host = with([](auto& c) { c.hosts = {"vehicle", "drone"}; });
  EXPECT_NE(host.find("key 'hosts': expected hosts among vehicle|base_station|sim|observer, got 'drone'"), std::string::npos)
      << host;
  EXPECT_NE(with([](auto& c) { c.hosts = {"sim", "sim"}; }).find("'sim' twice"), std::string::npos);
  EXPECT_NE(with([](auto& c) { c.domain_max = 231; }).find("key 'domain_max'"), std::string::npos);
  EXPECT_NE(with([](auto& c) { c.domain_min = 5, c.domain_max = 4; }).find(">= domain_min (5)"), std::string::npos);
  EXPECT_NE(with([](auto& c) { c.validity_days = 0; }).find("key 'validity_days'"), std::string::npos);
  EXPECT_NE(with([](auto& c) { c.key_type = "rsa"; }).find("expected prime256v1"), std::string::npos);
  EXPECT_NE(with([](auto& c) { c.rtps_protection = "sign"; }).find("NONE|SIGN|ENCRYPT, got 'sign'"),
            std::string::npos);
  EXPECT_NE(with([](auto& c) { c.simulation_topics = "open"; }).find("key 'simulation_topics'"), std::string::npos);
  // The payload of a flight stream is never left unencrypted: NONE is not a metadata choice.
  EXPECT_NE(with([](auto& c) { c.flight_metadata = "NONE"; }).find("key 'flight_metadata'"), std::string::npos);
  EXPECT_NE(with([](auto& c) { c.not_before_unix_s = 5; }).find("both validity overrides"), std::string::npos);
  EXPECT_NE(with([](auto& c) { c.not_before_unix_s = 5, c.not_after_unix_s = 5; }).find("key 'not_after_unix_s'"),
            std::string::npos);
}
