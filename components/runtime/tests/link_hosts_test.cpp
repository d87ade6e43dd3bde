// Host blocks and the RTPS port formula that tells the emulated link which host a datagram is for.
#include <gtest/gtest.h>

#include "mav_runtime/link_hosts.hpp"

using namespace mav::runtime;

TEST(LinkHosts, PortFormulaMatchesFastDdsDefaults) {
  EXPECT_EQ(metatraffic_unicast_port(0, 0), 7410u);
  EXPECT_EQ(user_unicast_port(0, 0), 7411u);
  EXPECT_EQ(metatraffic_unicast_port(3, 20), 7400u + 750 + 10 + 40);
  EXPECT_EQ(user_unicast_port(230, 79), 7400u + 250 * 230 + 11 + 158);  // the highest port in use
}

TEST(LinkHosts, PortNamesItsParticipant) {
  for (const int domain : {0, 1, 57, 230}) {
    for (int id = 0; id < 100; ++id) {
      EXPECT_EQ(participant_of_port(metatraffic_unicast_port(domain, id), domain), id);
      EXPECT_EQ(participant_of_port(user_unicast_port(domain, id), domain), id);
    }
  }
  EXPECT_EQ(participant_of_port(7400, 0), std::nullopt);  // discovery multicast
  EXPECT_EQ(participant_of_port(7401, 0), std::nullopt);  // user multicast
  EXPECT_EQ(participant_of_port(7660, 0), std::nullopt);  // domain 1's first port, not id 125
  EXPECT_EQ(participant_of_port(7660, 1), 0);
  EXPECT_EQ(participant_of_port(17000, 0), std::nullopt);
}

TEST(LinkHosts, BlocksAreDisjointAndNamed) {
  EXPECT_EQ(host_block("sim").first_participant_id, 0);
  EXPECT_EQ(host_block("vehicle").first_participant_id, 20);
  EXPECT_EQ(host_block("base_station").first_participant_id, 40);
  EXPECT_EQ(host_block("").first_participant_id, 60);
  // A tool with a security identity is in the tools' block (an alias, not a fifth block).
  EXPECT_EQ(host_block("observer").first_participant_id, 60);
  EXPECT_EQ(host_block("observer").side, LinkSide::kNone);
  EXPECT_EQ(participant_id_span(), 80);
  for (int id = 0; id < participant_id_span(); ++id) {
    ASSERT_NE(block_of_participant(id), nullptr) << id;
    EXPECT_EQ(block_of_participant(id)->name, host_blocks()[static_cast<std::size_t>(id / 20)].name);
  }
  EXPECT_EQ(block_of_participant(80), nullptr);
  try {
    host_block("groundstation");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "host 'groundstation' has no participant-id block for lossy-udp; expected "
                           "sim|vehicle|base_station, or no host for a tool");
  }
}

TEST(LinkHosts, OnlyTheRadioLinkIsCrossed) {
  const LinkSide vehicle = host_block("vehicle").side, sim = host_block("sim").side;
  const LinkSide base = host_block("base_station").side, tool = host_block("").side;
  EXPECT_TRUE(crosses_link(vehicle, base));
  EXPECT_TRUE(crosses_link(base, sim));
  EXPECT_FALSE(crosses_link(vehicle, vehicle));
  EXPECT_FALSE(crosses_link(sim, vehicle));  // the simulator stands in for the airframe
  EXPECT_FALSE(crosses_link(tool, base));
  EXPECT_FALSE(crosses_link(vehicle, tool));
}
