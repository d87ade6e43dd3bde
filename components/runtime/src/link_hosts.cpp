#include "mav_runtime/link_hosts.hpp"

#include <algorithm>
#include <stdexcept>

namespace mav::runtime {

const std::vector<HostBlock>& host_blocks() {
  static const std::vector<HostBlock> blocks{
      {"sim", 0, 20, LinkSide::kVehicle},
      {"vehicle", 20, 20, LinkSide::kVehicle},
      {"base_station", 40, 20, LinkSide::kBaseStation},
      {"", 60, 20, LinkSide::kNone},
  };
  return blocks;
}

const HostBlock& host_block(std::string_view host) {
  // A tool with a DDS Security identity (mav_security's listen-only "observer") is still a tool:
  // the tools' block, never behind the emulated link (and no host a deploy file may name).
  if (host == "observer") host = "";
  for (const auto& b : host_blocks()) {
    if (b.name == host) return b;
  }
  std::string names;
  for (const auto& b : host_blocks()) {
    if (!b.name.empty()) names += (names.empty() ? "" : "|") + b.name;
  }
  throw std::invalid_argument("host '" + std::string(host) + "' has no participant-id block for lossy-udp; expected " +
                              names + ", or no host for a tool");
}

const HostBlock* block_of_participant(int participant_id) {
  for (const auto& b : host_blocks()) {
    if (participant_id >= b.first_participant_id && participant_id < b.first_participant_id + b.participant_ids) {
      return &b;
    }
  }
  return nullptr;
}

int participant_id_span() {
  int span = 0;
  for (const auto& b : host_blocks()) span = std::max(span, b.first_participant_id + b.participant_ids);
  return span;
}

bool crosses_link(LinkSide from, LinkSide to) {
  return from != LinkSide::kNone && to != LinkSide::kNone && from != to;
}

std::uint32_t metatraffic_unicast_port(int domain_id, int participant_id, const RtpsPortParameters& p) {
  return p.port_base + p.domain_id_gain * static_cast<std::uint32_t>(domain_id) + p.offset_metatraffic_unicast +
         p.participant_id_gain * static_cast<std::uint32_t>(participant_id);
}

std::uint32_t user_unicast_port(int domain_id, int participant_id, const RtpsPortParameters& p) {
  return p.port_base + p.domain_id_gain * static_cast<std::uint32_t>(domain_id) + p.offset_user_unicast +
         p.participant_id_gain * static_cast<std::uint32_t>(participant_id);
}

std::optional<int> participant_of_port(std::uint32_t port, int domain_id, const RtpsPortParameters& p) {
  if (p.participant_id_gain == 0) return std::nullopt;
  const std::uint32_t domain_base = p.port_base + p.domain_id_gain * static_cast<std::uint32_t>(domain_id);
  for (const std::uint32_t offset : {p.offset_metatraffic_unicast, p.offset_user_unicast}) {
    if (port < domain_base + offset) continue;
    const std::uint32_t rest = port - domain_base - offset;
    // Ports past this domain's span belong to the next domain, not to a high participant id.
    if (rest % p.participant_id_gain == 0 && rest + offset < p.domain_id_gain) {
      return static_cast<int>(rest / p.participant_id_gain);
    }
  }
  return std::nullopt;
}

}  // namespace mav::runtime
