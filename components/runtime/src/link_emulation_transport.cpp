#include "link_emulation_transport.hpp"

#include <fastdds/rtps/common/LocatorList.hpp>
#include <fastdds/rtps/network/SenderResource.h>
#include <fastrtps/utils/IPLocator.h>

#include <pthread.h>

#include <chrono>

namespace mav::runtime {

namespace rtps = eprosima::fastdds::rtps;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;
using eprosima::fastrtps::rtps::LocatorList_t;
using eprosima::fastrtps::rtps::octet;

namespace {

std::int64_t steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void bump(std::atomic<std::uint64_t>* counter) {
  if (counter != nullptr) counter->fetch_add(1, std::memory_order_relaxed);
}

/// How long the emulation thread may block on a full socket buffer before it drops the datagram.
constexpr auto kSendTimeout = std::chrono::milliseconds(50);

}  // namespace

LinkEmulationTransportDescriptor::LinkEmulationTransportDescriptor(
    std::shared_ptr<rtps::UDPv4TransportDescriptor> udp, LinkEmulationConfig c)
    : ChainingTransportDescriptor(std::move(udp)), config(std::move(c)) {}

rtps::TransportInterface* LinkEmulationTransportDescriptor::create_transport() const {
  return new LinkEmulationTransport(*this);
}

LinkEmulationTransport::LinkEmulationTransport(const LinkEmulationTransportDescriptor& descriptor)
    : ChainingTransport(descriptor),
      descriptor_(descriptor),
      emulating_(descriptor.config.options.enabled() && descriptor.config.own_side != LinkSide::kNone),
      model_(descriptor.config.options) {}

LinkEmulationTransport::~LinkEmulationTransport() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  own_senders_.clear();  // before the transport they belong to
  own_udp_.reset();
}

bool LinkEmulationTransport::init(const eprosima::fastrtps::rtps::PropertyPolicy* properties) {
  if (!ChainingTransport::init(properties)) return false;
  if (!emulating_) return true;
  // A UDPv4 transport of our own for the delayed sends: the one Fast DDS drives opens its output
  // sockets only once (its first OpenOutputChannel), so sharing it would take them from Fast DDS.
  own_udp_.reset(descriptor_.low_level_descriptor->create_transport());
  if (!own_udp_ || !own_udp_->init(properties)) return false;
  Locator_t any_port;
  any_port.kind = LOCATOR_KIND_UDPv4;
  IPLocator::setIPv4(any_port, "127.0.0.1");
  any_port.port = 0;  // an ephemeral source port, like Fast DDS's own output sockets
  if (!own_udp_->OpenOutputChannel(own_senders_, any_port) || own_senders_.empty()) return false;
  thread_ = std::thread([this] {
    pthread_setname_np(pthread_self(), "mav_link");  // visible in top -H and /proc/<pid>/task
    run();
  });
  return true;
}

bool LinkEmulationTransport::crosses_link(const Locator_t& destination) const {
  const LinkEmulationConfig& c = descriptor_.config;
  const auto participant = participant_of_port(destination.port, c.domain_id, c.ports);
  if (!participant) return false;
  const HostBlock* block = block_of_participant(*participant);
  return block != nullptr && runtime::crosses_link(c.own_side, block->side);
}

bool LinkEmulationTransport::send(eprosima::fastrtps::rtps::SenderResource* low_sender_resource,
                                  const octet* send_buffer, std::uint32_t send_buffer_size,
                                  eprosima::fastrtps::rtps::LocatorsIterator* destination_locators_begin,
                                  eprosima::fastrtps::rtps::LocatorsIterator* destination_locators_end,
                                  const std::chrono::steady_clock::time_point& timeout) {
  if (!emulating_) {
    return low_sender_resource->send(send_buffer, send_buffer_size, destination_locators_begin,
                                     destination_locators_end, timeout);
  }
  LocatorList_t direct;
  std::vector<Locator_t> across;
  // The low-level send advances the iterator it is given, so split the destinations first.
  for (auto& it = *destination_locators_begin; it != *destination_locators_end; ++it) {
    if (crosses_link(*it)) {
      across.push_back(*it);
    } else {
      direct.push_back(*it);
    }
  }
  bool ok = true;
  if (!direct.empty()) {
    rtps::Locators begin(direct.begin());
    rtps::Locators end(direct.end());
    ok = low_sender_resource->send(send_buffer, send_buffer_size, &begin, &end, timeout);
  }
  if (across.empty()) return ok;

  auto datagram = std::make_shared<const std::vector<octet>>(send_buffer, send_buffer + send_buffer_size);
  bool queued = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const std::int64_t now_ns = steady_now_ns();
    for (const auto& destination : across) {
      // One datagram per destination, as unicast puts one per destination on the air.
      const LinkDecision d = model_.on_datagram(now_ns, send_buffer_size);
      bump(descriptor_.config.counters.emulated);
      if (descriptor_.config.counters.bytes != nullptr)
        descriptor_.config.counters.bytes->fetch_add(send_buffer_size, std::memory_order_relaxed);
      if (d.drop == LinkDrop::kLoss || d.drop == LinkDrop::kOutage) bump(descriptor_.config.counters.lost);
      if (d.drop == LinkDrop::kQueueFull) bump(descriptor_.config.counters.queue_drops);
      if (d.dropped()) continue;
      pending_.push_back(Pending{d.leave_ns, destination, datagram});
      queued = true;
    }
  }
  if (queued) wake_.notify_one();
  return ok;  // a datagram lost on the link was still sent, as far as the writer can know
}

void LinkEmulationTransport::receive(rtps::TransportReceiverInterface* next_receiver, const octet* receive_buffer,
                                     std::uint32_t receive_buffer_size, const Locator_t& local_locator,
                                     const Locator_t& remote_locator) {
  // Emulation happens at the sender, which knows the destination; received data pass through.
  next_receiver->OnDataReceived(receive_buffer, receive_buffer_size, local_locator, remote_locator);
}

void LinkEmulationTransport::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_) {
    if (pending_.empty()) {
      wake_.wait(lock);
      continue;
    }
    const std::int64_t leave_ns = pending_.front().leave_ns;
    if (steady_now_ns() < leave_ns) {
      wake_.wait_until(lock, std::chrono::steady_clock::time_point(std::chrono::nanoseconds(leave_ns)));
      continue;
    }
    Pending next = std::move(pending_.front());
    pending_.pop_front();
    lock.unlock();
    // Each destination is opened once on our transport before the first send to it: the UDPv4
    // transport keeps per-destination statistics entries and asserts that they exist.
    if (opened_.insert(next.destination).second) own_udp_->OpenOutputChannel(own_senders_, next.destination);
    LocatorList_t one;
    one.push_back(next.destination);
    rtps::Locators begin(one.begin());
    rtps::Locators end(one.end());
    own_senders_.front()->send(next.datagram->data(), static_cast<std::uint32_t>(next.datagram->size()), &begin,
                               &end, std::chrono::steady_clock::now() + kSendTimeout);
    lock.lock();
  }
}

}  // namespace mav::runtime
