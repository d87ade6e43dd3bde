#pragma once
// A DDS participant of one component: created from an XML participant profile, with its
// transport restricted to loopback (optionally with the radio link emulated) or taken from the
// profile, and the factory of typed
// publishers and subscribers. This header does not include Fast DDS headers: the generated
// PubSubTypes a node uses already bring the one it needs (TopicDataType).
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mav_runtime/counters.hpp"
#include "mav_runtime/link_emulation.hpp"
#include "mav_runtime/lockstep.hpp"
#include "mav_runtime/log.hpp"
#include "mav_runtime/transport.hpp"

namespace eprosima::fastdds::dds {
class TopicDataType;
}

namespace mav::runtime {

struct ParticipantOptions {
  int domain_id = 0;                      // [0, 230]: higher ids overflow Fast DDS's port formula
  std::string qos_file;                   // Fast DDS XML profiles; empty: <source>/config/qos/profiles.xml
  std::string participant_profile = "wired";
  Transport transport = Transport::kShm;
  std::string name = "mav";               // participant name, shown by discovery tools
  /// Deploy host this participant runs on (sim|vehicle|base_station, "" = none: a tool). Only
  /// lossy-udp uses it: it picks the participant-id block that tells the hosts apart.
  std::string host;
  /// lossy-udp: what the radio link does to this participant's datagrams to the other side of
  /// the link (the base station for vehicle and sim hosts, and the reverse). Ignored otherwise.
  LinkEmulationOptions link;
  /// Lockstep (lockstep.hpp): every endpoint reliable and deep enough that nothing is lost or
  /// overwritten while the simulator waits; a member keeps what it takes for its next tick.
  LockstepRole lockstep = LockstepRole::kNone;
  /// Lockstep: topics neither counted nor deferred (the clock, the acks, the heartbeat).
  std::vector<std::string> lockstep_exempt_topics;
  /// DDS Security directory (`mav security init`; mav_security/layout.hpp), "" = security off.
  /// Set: the participant authenticates as `host` (its certificate and permissions in
  /// <dir>/<host>/), talks only to participants of the same identity CA, and may publish and
  /// subscribe only what the host's signed permissions grant; the governance decides what is
  /// signed or encrypted. The directory is checked before anything else.
  std::string security_dir;
};

/// When a sample was written (source clock) and taken here (local wall clock), in ns.
struct ReceiveInfo {
  std::int64_t source_t_ns = 0;
  std::int64_t receive_t_ns = 0;
};

/// A topic seen through discovery, with how many remote writers and readers it has.
struct DiscoveredTopic {
  std::string topic;
  std::string type_name;
  int writers = 0;
  int readers = 0;
};

namespace detail {

/// Type-erased DataWriter: the typed Publisher<T> is a thin shell over it.
class WriterCore {
 public:
  virtual ~WriterCore() = default;
  virtual bool write(const void* sample) = 0;
  virtual std::size_t matched_readers() const = 0;
  virtual const std::string& topic() const = 0;
};

/// Type-erased DataReader with validation, counting and callback delivery.
class ReaderCore {
 public:
  virtual ~ReaderCore() = default;
  virtual std::size_t matched_writers() const = 0;
  virtual std::uint64_t received() const = 0;
  virtual std::uint64_t rejected() const = 0;
  virtual const std::string& topic() const = 0;
};

/// Returns a reason when the sample must be dropped.
using ErasedValidator = std::function<std::optional<std::string>(const void* sample)>;
using ErasedHandler = std::function<void(const void* sample, const ReceiveInfo& info)>;

}  // namespace detail

/// A serialized sample exactly as it came off the wire: 4-byte CDR encapsulation + body.
struct RawSample {
  std::vector<std::uint8_t> cdr;
  ReceiveInfo info;
};

/// Makes participants of this process talk to each other through their transport instead of
/// Fast DDS's in-process shortcut, so a test or benchmark in one process measures the transport.
/// Process-wide (a Fast DDS library setting); call before creating participants.
void disable_intraprocess_delivery();

class Participant {
 public:
  /// Throws mav::config::ConfigError for a malformed QoS file or an unknown profile name, and
  /// std::runtime_error when Fast DDS refuses to create the participant or when the security
  /// directory does not hold valid credentials for the host ("security: <file>: <what>").
  Participant(const ParticipantOptions& options, Logger& log, Counters& counters);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  const ParticipantOptions& options() const;
  Logger& log();
  Counters& counters();

  /// Type-erased endpoints; `type` is a fresh instance of the generated PubSubType. With
  /// security, an endpoint the host's permissions do not grant throws std::runtime_error.
  std::shared_ptr<detail::WriterCore> create_writer(std::unique_ptr<eprosima::fastdds::dds::TopicDataType> type,
                                                    const std::string& topic, const std::string& profile);
  std::shared_ptr<detail::ReaderCore> create_reader(std::unique_ptr<eprosima::fastdds::dds::TopicDataType> type,
                                                    const std::string& topic, const std::string& profile,
                                                    detail::ErasedValidator validator, detail::ErasedHandler handler);

  /// Endpoints over raw CDR bytes of any type, for tools (topic hz/echo, record/replay).
  /// `keyed` must match the writer's type or DDS will not match the two.
  std::shared_ptr<detail::ReaderCore> create_raw_reader(const std::string& type_name, bool keyed,
                                                        const std::string& topic, const std::string& profile,
                                                        std::function<void(const RawSample&)> handler);
  /// The same without a copy: `cdr` views the reader's own buffer, valid during the call only
  /// (a recorder copies it once into a buffer it reuses; at 30 MB/s of images and depth maps
  /// the per-sample allocations of RawSample cost more than the recording itself).
  std::shared_ptr<detail::ReaderCore> create_raw_view_reader(
      const std::string& type_name, bool keyed, const std::string& topic, const std::string& profile,
      std::function<void(std::span<const std::uint8_t> cdr, const ReceiveInfo& info)> handler);

  /// Lockstep: the simulated time each written sample is stamped with (a member: its tick + 1 ns;
  /// the coordinator: the step its truth belongs to). Unset: Fast DDS stamps the wall clock.
  void set_source_clock(std::function<std::int64_t()> now_ns);
  /// Lockstep member: hands every kept sample due at `tick_ns` (lockstep_sample_due) to its
  /// callback, reader by reader in creation order, each reader's samples in arrival order.
  void deliver_lockstep(std::int64_t tick_ns);
  /// Lockstep: written/taken counts of every counted endpoint, for the step acknowledgement.
  LockstepCounts lockstep_counts() const;
  /// Lockstep member: called (on a DDS thread) after a sample was taken and kept.
  void set_lockstep_activity(std::function<void()> on_sample_kept);

  /// Topics other participants on this domain announced so far.
  std::vector<DiscoveredTopic> discovered_topics() const;
  /// Names of the remote participants discovered so far.
  std::vector<std::string> discovered_participants() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mav::runtime
