#pragma once
// Publishes bad samples onto every topic of the system while a flight goes on (issue 9, "Bad
// input"; `mav fly --garbage`): raw garbage (random bytes, with and without a CDR header) and
// type-correct absurd samples (mav_introspection/absurd_sample.hpp: NaN, huge values, wrong
// sizes, stamps decades away), in turn, at a fixed rate per topic, from its own participant and
// thread. What a node must do with them: reject, count, keep running.
#include <atomic>
#include <cstdint>
#include <map>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "mav_runtime/participant.hpp"

namespace mav::tools {

struct GarbageOptions {
  double rate_hz = 50.0;      ///< samples per second on each topic
  double start_sim_s = 5.0;   ///< simulated time of the first (the vehicle is airborne by then)
  std::uint64_t seed = 1;
};

/// "RATE[@START_S]", e.g. "50" or "100@10"; throws std::invalid_argument naming the allowed ranges.
GarbageOptions parse_garbage_spec(const std::string& spec);

class GarbageInjector {
 public:
  /// One raw writer per stream of mav_runtime/topics.hpp (the vehicle's and rt/clock), typed as
  /// the stream's own type (keyed where it is keyed) so that every reader matches it.
  GarbageInjector(runtime::Participant& participant, const std::string& vehicle_id, GarbageOptions options);
  ~GarbageInjector();
  GarbageInjector(const GarbageInjector&) = delete;
  GarbageInjector& operator=(const GarbageInjector&) = delete;

  /// Starts publishing (idempotent); stop() or the destructor ends it.
  void start();
  void stop();
  bool started() const { return thread_.joinable(); }

  /// {"rate_hz", "topics", "sent", "garbage", "absurd", "per_topic": {topic: sent}}.
  nlohmann::ordered_json summary() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::jthread thread_;
};

}  // namespace mav::tools
