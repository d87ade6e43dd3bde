#pragma once
// `mav bench link`: the vehicle - base station radio link's streams across the emulated link
// (lossy-udp), with Fast DDS's default QoS or the tuned profiles of config/qos/profiles.xml.
namespace CLI {
class App;
}

namespace mav::tools {

/// Adds `link` under `bench` (bench_link.cpp).
void register_link_benchmark(CLI::App& bench);

}  // namespace mav::tools
