#pragma once
// `mav security init|check`: DDS Security credentials for a deployment (mav_security), and the
// latency/CPU cost of running the flight system's streams secured, for `mav bench dds --security`.
#include <cstddef>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace mav::tools {

void register_security_command(CLI::App& app);

struct SecurityBenchOptions {
  std::string security_dir;                  // `mav security init` set with vehicle and base_station
  std::vector<std::string> transports = {"shm", "udp"};
  int domain_id = 0;
  std::size_t samples = 1000;  // measured messages per case and mode
  std::size_t warmup = 100;    // discarded first, per run
  std::size_t rounds = 5;      // plain and secured alternate this many times; samples pooled
  std::string qos_file;        // empty: default profiles
};

/// One message over one transport, without and with security, side by side.
struct SecurityBenchRow {
  std::string message;     // "image_640x480_mono8" | "vehicle_state" | "trajectory"
  std::string direction;   // "vehicle->base_station" or the reverse
  std::string transport;   // "shm" | "udp"
  std::string protection;  // governance data protection of the topic: SIGN | ENCRYPT
  std::size_t payload_bytes = 0;
  struct Side {
    std::size_t samples = 0, lost = 0;
    double p50_us = 0, p95_us = 0, p99_us = 0;
    double cpu_us_per_message = 0;  // process CPU (both participants, every thread) per message
  } plain, secured;
};

/// One-way latency (writer to reader callback, one process, steady clock) of the 640x480 image
/// (vehicle -> base station), the vehicle state (same direction) and a trajectory (base station
/// -> vehicle), each on a topic the host's permissions grant, plain participants against the
/// vehicle and base_station identities of `security_dir`. Progress on stderr.
std::vector<SecurityBenchRow> run_security_bench(const SecurityBenchOptions& options);

}  // namespace mav::tools
