#pragma once
// Test support: every test process gets its own DDS domain, restricted to this machine
// (shared memory, or UDPv4 on 127.0.0.1 with builtin transports off), so tests run in parallel
// with each other and with a running system without seeing each other.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "mav_runtime/participant.hpp"

namespace mav::test {

/// A domain id in [1, 229] derived from the process id, as Fast DDS's own tests do.
inline int test_domain_id() { return 1 + static_cast<int>(::getpid() % 229); }

/// Waits until `predicate` holds, polling; false on timeout.
inline bool wait_until(const std::function<bool()>& predicate,
                       std::chrono::milliseconds timeout = std::chrono::seconds(5)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!predicate()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

/// One participant on this test's domain (intra-process delivery off, so the test's own
/// publishers and subscribers go through the transport as a separate process's would).
class TestParticipant {
 public:
  explicit TestParticipant(const std::string& name, std::optional<runtime::Transport> transport = std::nullopt) {
    runtime::disable_intraprocess_delivery();
    runtime::ParticipantOptions o;
    o.domain_id = test_domain_id();
    if (transport) o.transport = *transport;
    o.name = name;
    participant_ = std::make_unique<runtime::Participant>(o, log, counters);
  }
  runtime::Participant& participant() { return *participant_; }
  runtime::Logger log{runtime::LogLevel::kWarn};
  runtime::Counters counters;

 private:
  std::unique_ptr<runtime::Participant> participant_;
};

/// Two participants (a "sender" and a "receiver") on this test's domain and a given transport.
class DdsPair {
 public:
  explicit DdsPair(runtime::Transport transport, const std::string& profile = "wired") {
    runtime::disable_intraprocess_delivery();
    runtime::ParticipantOptions o;
    o.domain_id = test_domain_id();
    o.transport = transport;
    o.participant_profile = profile;
    o.name = "test_sender";
    sender = std::make_unique<runtime::Participant>(o, log, counters_a);
    o.name = "test_receiver";
    receiver = std::make_unique<runtime::Participant>(o, log, counters_b);
  }
  runtime::Logger log{runtime::LogLevel::kWarn};
  runtime::Counters counters_a, counters_b;
  std::unique_ptr<runtime::Participant> sender;
  std::unique_ptr<runtime::Participant> receiver;
};

}  // namespace mav::test
