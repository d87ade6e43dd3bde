#include "loopback_transports.hpp"

#include <arpa/inet.h>
#include <fastdds/rtps/transport/TCPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/file.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "mav_files/atomic_file.hpp"
#include "mav_runtime/link_hosts.hpp"

namespace mav::runtime {

namespace {

namespace rtps = eprosima::fastdds::rtps;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

constexpr const char* kLoopback = "127.0.0.1";
// Participants of one domain over TCP listen on consecutive ports from this base; each knows
// the others by trying the whole range (there is no multicast to find them).
constexpr int kTcpBasePort = 17000;
constexpr int kTcpSlotsPerDomain = 20;

Locator_t loopback_locator(std::int32_t kind, std::uint32_t port) {
  Locator_t locator;
  locator.kind = kind;
  IPLocator::setIPv4(locator, kLoopback);
  locator.port = port;
  return locator;
}

// Socket buffers for loopback UDP: the kernel default (~200 kB) overflows on one 300 kB image
// burst, and every overflow costs a NACK round trip. 4 MB is this kind of machine's rmem_max.
constexpr std::uint32_t kLoopbackSocketBufferBytes = 4 * 1024 * 1024;
// Shared-memory segment per participant. Fast DDS's default (512 kB) is smaller than one
// sensors step (raw front image 300 kB + JPEG + 1.2 MB true depth) and one 2.4 MB depth map: a
// best-effort sample whose buffers cannot be allocated while readers still hold the last ones is
// silently lost. Measured in a 25 m mav fly mission: the direct VO got 188 of 255 JPEG frames
// (26 % lost) at 512 kB, and (see docs/results.md) all but a few at 16 MB. Pages are only used
// as buffers are, in /dev/shm.
constexpr std::uint32_t kShmSegmentBytes = 16 * 1024 * 1024;

/// The UDP descriptor of the profile, if any: "wireless" keeps its small datagrams on loopback.
std::shared_ptr<rtps::UDPv4TransportDescriptor> profile_udp(const eprosima::fastdds::dds::DomainParticipantQos& qos) {
  for (const auto& t : qos.transport().user_transports) {
    if (auto udp = std::dynamic_pointer_cast<rtps::UDPv4TransportDescriptor>(t)) return udp;
  }
  return nullptr;
}

/// A participant id of `domain_id` that no participant of this machine used recently: the next
/// one after the last handed out (a counter file per domain, read and written under the caller's
/// PortProbeLock) whose shared-memory ports do not exist, wrapping at the port formula's limit;
/// -1 (Fast DDS picks) when every id has ports. Why not Fast DDS's own choice, the lowest id
/// whose port it can lock: a SIGKILLed participant leaves its ports behind, Fast DDS 2.9 gives a
/// restarted process the same id, recreates the port segment under the same name, and every live
/// writer keeps pushing into the old, unlinked one it still has mapped — the restarted process
/// discovers everyone and receives nothing, for good (eProsima/Fast-DDS issues 2811, 5053;
/// measured here: a restarted `sensors` got 0 of 20,000 ground-truth samples). Nor "the lowest id
/// without port files": a dead id's files can vanish while live peers still have its old segment
/// mapped (measured: four base-station processes restarted together formed a group of their own).
constexpr int kShmParticipantIds = 120;  // ids handed out in turn; the port formula allows ~120 per domain

int fresh_shm_participant_id(int domain_id, const eprosima::fastdds::dds::DomainParticipantQos& qos) {
  const auto& port = qos.wire_protocol().port;
  const RtpsPortParameters p{port.portBase, port.domainIDGain, port.participantIDGain, port.offsetd1, port.offsetd3};
  int limit = 0;  // ids whose ports fit in 16 bits
  while (limit < kShmParticipantIds && user_unicast_port(domain_id, limit, p) <= 65535) ++limit;
  if (limit == 0) return -1;
  const auto counter_path =
      std::filesystem::temp_directory_path() / ("mav_dds_shm_ids_domain" + std::to_string(domain_id));
  int next = 0;
  if (FILE* f = std::fopen(counter_path.c_str(), "r")) {
    if (std::fscanf(f, "%d", &next) != 1) next = 0;
    std::fclose(f);
  }
  const auto exists = [](std::uint32_t n) {
    return std::filesystem::exists("/dev/shm/fastrtps_port" + std::to_string(n));
  };
  for (int k = 0; k < limit; ++k) {
    const int id = ((next % limit) + limit + k) % limit;
    if (exists(metatraffic_unicast_port(domain_id, id, p)) || exists(user_unicast_port(domain_id, id, p))) continue;
    // Replaced whole: a process starting at the same instant reads the old id or the new one,
    // never an empty file. Best effort, as before (a read-only /tmp only loses the rotation).
    try {
      files::write_file_atomically(counter_path, std::to_string(id + 1) + "\n");
    } catch (const std::runtime_error&) {
    }
    return id;
  }
  return -1;
}

/// True when `port` on 127.0.0.1 can be bound now with a socket of `type` (SOCK_STREAM/SOCK_DGRAM).
bool port_free(int type, int port) {
  const int fd = ::socket(AF_INET, type, 0);
  if (fd < 0) return false;
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  ::inet_pton(AF_INET, kLoopback, &addr.sin_addr);
  const bool ok = ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
  ::close(fd);
  return ok;
}

bool tcp_port_free(int port) { return port_free(SOCK_STREAM, port); }

/// UDPv4 restricted to 127.0.0.1 with unicast discovery: the udp transport, and the low level of
/// lossy-udp. `peers_range` participant ids are announced to at start.
std::shared_ptr<rtps::UDPv4TransportDescriptor> loopback_udp(eprosima::fastdds::dds::DomainParticipantQos& qos,
                                                            std::uint32_t peers_range) {
  auto udp = std::make_shared<rtps::UDPv4TransportDescriptor>();
  udp->sendBufferSize = kLoopbackSocketBufferBytes;
  udp->receiveBufferSize = kLoopbackSocketBufferBytes;
  if (auto from_profile = profile_udp(qos)) {
    udp->maxMessageSize = from_profile->maxMessageSize;
    if (from_profile->sendBufferSize != 0) udp->sendBufferSize = from_profile->sendBufferSize;
    if (from_profile->receiveBufferSize != 0) udp->receiveBufferSize = from_profile->receiveBufferSize;
  }
  udp->interfaceWhiteList = {kLoopback};
  udp->maxInitialPeersRange = peers_range;
  auto& builtin = qos.wire_protocol().builtin;
  // Explicit unicast locators (port 0: Fast DDS picks the participant's ports) replace the
  // default multicast discovery locators; peers are found by unicast to 127.0.0.1.
  builtin.initialPeersList.clear();
  builtin.initialPeersList.push_back(loopback_locator(LOCATOR_KIND_UDPv4, 0));
  builtin.metatrafficMulticastLocatorList.clear();
  builtin.metatrafficUnicastLocatorList.clear();
  builtin.metatrafficUnicastLocatorList.push_back(loopback_locator(LOCATOR_KIND_UDPv4, 0));
  qos.wire_protocol().default_multicast_locator_list.clear();
  qos.wire_protocol().default_unicast_locator_list.clear();
  qos.wire_protocol().default_unicast_locator_list.push_back(loopback_locator(LOCATOR_KIND_UDPv4, 0));
  return udp;
}

RtpsPortParameters port_parameters(const eprosima::fastdds::dds::DomainParticipantQos& qos) {
  const auto& p = qos.wire_protocol().port;
  RtpsPortParameters out;
  out.port_base = p.portBase;
  out.domain_id_gain = p.domainIDGain;
  out.participant_id_gain = p.participantIDGain;
  out.offset_metatraffic_unicast = p.offsetd1;
  out.offset_user_unicast = p.offsetd3;
  return out;
}

/// lossy-udp: the first participant id of the host's block whose two unicast ports are free,
/// set explicitly (so Fast DDS never shifts a busy port into another host's block), and the
/// UDPv4 transport wrapped in the link emulation.
void apply_lossy_udp(const TransportRequest& request, eprosima::fastdds::dds::DomainParticipantQos& qos) {
  const HostBlock& block = host_block(request.host);
  const RtpsPortParameters ports = port_parameters(qos);
  int chosen = -1;
  for (int id = block.first_participant_id; id < block.first_participant_id + block.participant_ids; ++id) {
    const auto meta = static_cast<int>(metatraffic_unicast_port(request.domain_id, id, ports));
    const auto user = static_cast<int>(user_unicast_port(request.domain_id, id, ports));
    if (port_free(SOCK_DGRAM, meta) && port_free(SOCK_DGRAM, user)) {
      chosen = id;
      break;
    }
  }
  if (chosen < 0) {
    throw std::runtime_error("lossy-udp: no free participant id in [" + std::to_string(block.first_participant_id) +
                             ", " + std::to_string(block.first_participant_id + block.participant_ids) +
                             ") of host '" + block.name + "' on domain " + std::to_string(request.domain_id) + " (" +
                             std::to_string(block.participant_ids) + " participants per host)");
  }
  auto udp = loopback_udp(qos, static_cast<std::uint32_t>(participant_id_span()));
  qos.wire_protocol().participant_id = chosen;
  qos.wire_protocol().builtin.metatrafficUnicastLocatorList.clear();
  qos.wire_protocol().builtin.metatrafficUnicastLocatorList.push_back(
      loopback_locator(LOCATOR_KIND_UDPv4, metatraffic_unicast_port(request.domain_id, chosen, ports)));
  qos.wire_protocol().default_unicast_locator_list.clear();
  qos.wire_protocol().default_unicast_locator_list.push_back(
      loopback_locator(LOCATOR_KIND_UDPv4, user_unicast_port(request.domain_id, chosen, ports)));

  LinkEmulationConfig config;
  config.options = request.link;
  config.own_side = block.side;
  config.domain_id = request.domain_id;
  config.ports = ports;
  config.counters = request.counters;
  qos.transport().use_builtin_transports = false;
  qos.transport().user_transports = {std::make_shared<LinkEmulationTransportDescriptor>(udp, config)};
}

}  // namespace

PortProbeLock::PortProbeLock(int domain_id) {
  const auto path = std::filesystem::temp_directory_path() / ("mav_dds_ports_domain" + std::to_string(domain_id) + ".lock");
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  // Without the file (read-only /tmp) probing still works, only without the guard against a
  // process probing the same port at the same instant.
  if (fd_ >= 0 && ::flock(fd_, LOCK_EX) != 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

PortProbeLock::~PortProbeLock() {
  if (fd_ < 0) return;
  ::flock(fd_, LOCK_UN);
  ::close(fd_);
}

std::unique_ptr<PortProbeLock> apply_transport(const TransportRequest& request,
                                               eprosima::fastdds::dds::DomainParticipantQos& qos) {
  const int domain_id = request.domain_id;
  auto& builtin = qos.wire_protocol().builtin;
  switch (request.transport) {
    case Transport::kProfile:
      return nullptr;
    case Transport::kShm: {
      // The lock keeps the chosen id ours until Fast DDS has opened its ports.
      auto lock = std::make_unique<PortProbeLock>(domain_id);
      qos.wire_protocol().participant_id = fresh_shm_participant_id(domain_id, qos);
      // Discovery by unicast UDP on 127.0.0.1, user data over shared memory (Fast DDS uses it for
      // every peer on this host when both are there). Not SHM discovery: every SIGKILLed
      // participant stays a listener of the domain's shared discovery port for good, and after a
      // few (measured: 5 kills of one component) a new participant's announcements reach no one.
      auto udp = loopback_udp(qos, kShmParticipantIds);
      qos.wire_protocol().default_unicast_locator_list.clear();  // each transport's own: SHM and UDP
      qos.transport().use_builtin_transports = false;
#if defined(__SANITIZE_THREAD__)
      // ThreadSanitizer build: user data over the same UDP loopback instead. TSan cannot follow
      // the ordering inside a shared-memory segment (the uninstrumented library's robust mutexes
      // and atomics in the segment, often across processes): every sample written there would
      // be reported as a race, in Fast DDS's memory, not this project's. The normal and the
      // ASan builds test the shared-memory path.
      qos.transport().user_transports = {udp};
#else
      auto shm = std::make_shared<rtps::SharedMemTransportDescriptor>();
      shm->segment_size(kShmSegmentBytes);
      qos.transport().user_transports = {shm, udp};
#endif
      return lock;
    }
    case Transport::kUdp: {
      auto udp = loopback_udp(qos, 32);  // up to 32 participants per domain on this host
      qos.transport().use_builtin_transports = false;
      qos.transport().user_transports = {udp};
      return nullptr;
    }
    case Transport::kLossyUdp: {
      auto lock = std::make_unique<PortProbeLock>(domain_id);
      apply_lossy_udp(request, qos);
      return lock;
    }
    case Transport::kTcp: {
      auto lock = std::make_unique<PortProbeLock>(domain_id);
      const int base = kTcpBasePort + domain_id * kTcpSlotsPerDomain;
      int own = -1;
      for (int p = base; p < base + kTcpSlotsPerDomain && own < 0; ++p) {
        if (tcp_port_free(p)) own = p;
      }
      if (own < 0) {
        throw std::runtime_error("no free TCP port in [" + std::to_string(base) + ", " +
                                 std::to_string(base + kTcpSlotsPerDomain) + ") for domain " +
                                 std::to_string(domain_id));
      }
      if (std::getenv("MAV_DEBUG_TCP")) std::fprintf(stderr, "tcp: listening on %d\n", own);
      auto tcp = std::make_shared<rtps::TCPv4TransportDescriptor>();
      tcp->add_listener_port(static_cast<std::uint16_t>(own));
      tcp->interfaceWhiteList = {kLoopback};
      tcp->enable_tcp_nodelay = true;  // small samples must not wait for Nagle's 40 ms delayed ack
      qos.transport().use_builtin_transports = false;
      qos.transport().user_transports = {tcp};
      // The participant id is the listening port's slot: unique on this machine (the ports are),
      // and it fixes the logical port (the RTPS port formula) a peer has to ask for. Left to Fast
      // DDS, ids count up per process, and a peer whose id is past the initial-peers range
      // (4 logical ports by default) is never found.
      const RtpsPortParameters ports = port_parameters(qos);
      qos.wire_protocol().participant_id = own - base;
      builtin.initialPeersList.clear();
      // Connect only to the participants that started before us (lower ports): each pair then
      // shares one connection, opened by the younger side.
      for (int p = base; p < own; ++p) {
        Locator_t peer = loopback_locator(LOCATOR_KIND_TCPv4, 0);
        IPLocator::setPhysicalPort(peer, static_cast<std::uint16_t>(p));
        IPLocator::setLogicalPort(peer, static_cast<std::uint16_t>(metatraffic_unicast_port(domain_id, p - base, ports)));
        builtin.initialPeersList.push_back(peer);
      }
      builtin.metatrafficMulticastLocatorList.clear();
      return lock;
    }
  }
  return nullptr;
}

}  // namespace mav::runtime
