#include "vo_node_options.hpp"

namespace mav::direct_vo {

VoNodeOptions VoNodeOptions::from_config(const config::Node& node) {
  VoNodeOptions o;
  if (node.is_null()) return o;
  node.reject_unknown_keys({"vo", "input", "depth_rate_hz", "input_wait_ms"});
  if (node.has("vo")) o.vo = DirectVoOptions::from_config(node.child("vo"));
  o.input = node.get_enum("input", o.input, {"compressed", "compressed_fec", "raw"});
  o.depth_rate_hz = node.get_double("depth_rate_hz", o.depth_rate_hz, {0.01, 1000.0});
  o.input_wait_ms = static_cast<int>(node.get_int("input_wait_ms", o.input_wait_ms, {0, 5000}));
  return o;
}

}  // namespace mav::direct_vo
