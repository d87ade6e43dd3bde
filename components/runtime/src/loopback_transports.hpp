#pragma once
// Transport set-up of a participant (internal to the runtime).
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <memory>
#include <string>

#include "mav_runtime/link_emulation.hpp"
#include "mav_runtime/transport.hpp"
#include "link_emulation_transport.hpp"

namespace mav::runtime {

/// What apply_transport() needs to know about the participant.
struct TransportRequest {
  Transport transport = Transport::kShm;
  int domain_id = 0;
  std::string host;            // lossy-udp: the deploy host, which picks the participant-id block
  LinkEmulationOptions link;   // lossy-udp: what the link does to datagrams to the other side
  LinkCounters counters;       // lossy-udp: where the transport counts what it dropped
};

/// Held while a participant whose ports were chosen by probing is created: a lock file per
/// domain (flock, so it also orders processes) makes probe-then-bind atomic for every runtime
/// participant on this machine.
class PortProbeLock {
 public:
  explicit PortProbeLock(int domain_id);
  ~PortProbeLock();
  PortProbeLock(const PortProbeLock&) = delete;
  PortProbeLock& operator=(const PortProbeLock&) = delete;

 private:
  int fd_ = -1;
};

/// shm: shared memory only (discovery included). udp: UDPv4 on 127.0.0.1 only, unicast
/// discovery to 127.0.0.1, no multicast. lossy-udp: as udp, with the participant id taken from
/// the host's block (link_hosts.hpp) and the UDPv4 transport wrapped in the link emulation
/// (link_emulation_transport.hpp). tcp: TCPv4 on 127.0.0.1 (TCP_NODELAY), each participant
/// listening on the first free port of the domain's range, with that port's slot as its
/// participant id, and connecting to the older ones by their exact logical ports. profile:
/// untouched.
/// Returns the lock to hold until the participant exists (null when nothing was probed).
/// Throws std::invalid_argument for a lossy-udp host without a block, std::runtime_error when
/// no port or participant id is free.
std::unique_ptr<PortProbeLock> apply_transport(const TransportRequest& request,
                                               eprosima::fastdds::dds::DomainParticipantQos& qos);

}  // namespace mav::runtime
