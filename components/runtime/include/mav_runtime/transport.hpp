#pragma once
// Which transport a participant uses. shm/udp/tcp/lossy-udp are restricted to this machine
// (127.0.0.1), as every local run and test must be; lossy-udp is udp with the radio link between
// the vehicle and base-station hosts emulated (link_emulation.hpp, link_hosts.hpp); "profile"
// takes the XML participant profile's transports as they are, for a deployment across real hosts.
#include <string>
#include <string_view>
#include <vector>

namespace mav::runtime {

enum class Transport { kShm, kUdp, kTcp, kLossyUdp, kProfile };

/// "shm|udp|tcp|lossy-udp|profile"; throws std::invalid_argument naming the allowed values.
Transport parse_transport(std::string_view text);
/// The names parse_transport() accepts, in that order.
const std::vector<std::string>& transport_names();
std::string_view to_string(Transport transport);

}  // namespace mav::runtime
