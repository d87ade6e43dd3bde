#pragma once
// Which host a participant belongs to, told from its UDP port, so that the link emulation can
// tell traffic across the radio link from traffic inside a host when every "host" of a deploy
// is a group of processes on 127.0.0.1. Pure: no Fast DDS here.
//
// Each host owns a fixed block of RTPS participant ids (lossy-udp picks the first free id of
// its host's block). The RTPS port formula (DDSI-RTPS 2.2, Sec. 9.6.1.1; Fast DDS's defaults
// PB = 7400, DG = 250, PG = 2, d1 = 10, d3 = 11) turns an id into the participant's ports:
//   discovery (metatraffic) unicast  PB + DG * domain + d1 + PG * participant_id
//   user-data unicast                PB + DG * domain + d3 + PG * participant_id
// and every datagram a participant sends goes to one of those two ports of its destination
// (there is no multicast on 127.0.0.1), so the destination port names the destination's host.
//
// The radio link of the paper's system (Sec. III, Fig. 2) is between the vehicle and the base
// station; the simulator stands in for the airframe and its sensors, so it is on the vehicle's
// side. Traffic is emulated only between the two sides, never inside one.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mav::runtime {

/// Which end of the radio link a host is on; kNone (tools, tests without a host) is on neither
/// and is never emulated.
enum class LinkSide { kNone, kVehicle, kBaseStation };

struct HostBlock {
  std::string name;        ///< deploy host name ("" = a participant that names no host)
  int first_participant_id = 0;
  int participant_ids = 20;  ///< participants of this host per domain
  LinkSide side = LinkSide::kNone;
};

/// sim 0-19 and vehicle 20-39 (vehicle side), base_station 40-59 (base-station side), and ""
/// 60-79 for everything that names no host (tools, tests).
const std::vector<HostBlock>& host_blocks();

/// The block of `host`; throws std::invalid_argument listing the known host names.
const HostBlock& host_block(std::string_view host);

/// The block holding `participant_id`, or nullptr.
const HostBlock* block_of_participant(int participant_id);

/// Ids 0 .. participant_id_span() - 1 belong to some host: the discovery range every
/// lossy-udp participant announces itself to.
int participant_id_span();

/// True when a datagram between these sides crosses the radio link.
bool crosses_link(LinkSide from, LinkSide to);

/// The port formula's parameters (Fast DDS's PortParameters defaults).
struct RtpsPortParameters {
  std::uint32_t port_base = 7400;
  std::uint32_t domain_id_gain = 250;
  std::uint32_t participant_id_gain = 2;
  std::uint32_t offset_metatraffic_unicast = 10;  // d1
  std::uint32_t offset_user_unicast = 11;         // d3
};

std::uint32_t metatraffic_unicast_port(int domain_id, int participant_id, const RtpsPortParameters& p = {});
std::uint32_t user_unicast_port(int domain_id, int participant_id, const RtpsPortParameters& p = {});

/// The participant whose discovery or user-data unicast port `port` is on `domain_id`, if any.
std::optional<int> participant_of_port(std::uint32_t port, int domain_id, const RtpsPortParameters& p = {});

}  // namespace mav::runtime
