#include "mav_runtime/transport.hpp"

#include <stdexcept>

namespace mav::runtime {

namespace {

constexpr Transport kAll[] = {Transport::kShm, Transport::kUdp, Transport::kTcp, Transport::kLossyUdp,
                              Transport::kProfile};

}  // namespace

const std::vector<std::string>& transport_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const Transport t : kAll) out.emplace_back(to_string(t));
    return out;
  }();
  return names;
}

Transport parse_transport(std::string_view text) {
  for (const Transport t : kAll) {
    if (text == to_string(t)) return t;
  }
  std::string allowed;
  for (const auto& n : transport_names()) allowed += (allowed.empty() ? "" : "|") + n;
  throw std::invalid_argument("transport must be one of " + allowed + ", got '" + std::string(text) + "'");
}

std::string_view to_string(Transport transport) {
  switch (transport) {
    case Transport::kShm: return "shm";
    case Transport::kUdp: return "udp";
    case Transport::kTcp: return "tcp";
    case Transport::kLossyUdp: return "lossy-udp";
    case Transport::kProfile: return "profile";
  }
  return "?";
}

}  // namespace mav::runtime
