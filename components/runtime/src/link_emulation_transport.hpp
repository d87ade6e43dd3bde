#pragma once
// The lossy-udp transport (internal to the runtime): Fast DDS's UDPv4 transport wrapped in a
// ChainingTransport that applies a LinkModel to every datagram crossing the radio link.
//
// Which datagrams cross the link: the participant knows its own host's side (link_hosts.hpp);
// each destination locator's port names the destination participant id, hence its host and
// side. Datagrams to the same side (and to ports of no known participant) are sent at once
// through the UDPv4 sender resource Fast DDS handed in; the others go through the model and,
// unless dropped, wait in a queue that one emulation thread per participant drains at their
// leave time through a UDPv4 transport and sender resource of its own (so they live exactly as
// long as this transport, unlike Fast DDS's, which the participant may close first; and Fast
// DDS's UDPv4 transport opens its output sockets only on the first OpenOutputChannel call). Discovery traffic is emulated like user data: a real link loses it too.
//
// The model is per participant, i.e. per process and direction: several components of one
// host each get the whole rate cap, where a real radio shares it between them.
#include <fastdds/rtps/transport/ChainingTransport.h>
#include <fastdds/rtps/transport/ChainingTransportDescriptor.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>

#include <atomic>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include "mav_runtime/link_emulation.hpp"
#include "mav_runtime/link_hosts.hpp"

namespace mav::runtime {

/// Counters the transport keeps (owned by the participant's Counters: they outlive it).
struct LinkCounters {
  std::atomic<std::uint64_t>* emulated = nullptr;     // datagrams that went through the model
  std::atomic<std::uint64_t>* lost = nullptr;         // ... lost on the air
  std::atomic<std::uint64_t>* queue_drops = nullptr;  // ... tail-dropped at the rate cap
  std::atomic<std::uint64_t>* bytes = nullptr;        // UDP payload bytes of the datagrams into the link
};

struct LinkEmulationConfig {
  LinkEmulationOptions options;
  LinkSide own_side = LinkSide::kNone;
  int domain_id = 0;
  RtpsPortParameters ports;
  LinkCounters counters;
};

class LinkEmulationTransportDescriptor : public eprosima::fastdds::rtps::ChainingTransportDescriptor {
 public:
  LinkEmulationTransportDescriptor(std::shared_ptr<eprosima::fastdds::rtps::UDPv4TransportDescriptor> udp,
                                   LinkEmulationConfig config);
  eprosima::fastdds::rtps::TransportInterface* create_transport() const override;

  LinkEmulationConfig config;
};

class LinkEmulationTransport : public eprosima::fastdds::rtps::ChainingTransport {
 public:
  explicit LinkEmulationTransport(const LinkEmulationTransportDescriptor& descriptor);
  ~LinkEmulationTransport() override;

  bool init(const eprosima::fastrtps::rtps::PropertyPolicy* properties = nullptr) override;
  eprosima::fastdds::rtps::TransportDescriptorInterface* get_configuration() override { return &descriptor_; }

  bool send(eprosima::fastrtps::rtps::SenderResource* low_sender_resource,
            const eprosima::fastrtps::rtps::octet* send_buffer, std::uint32_t send_buffer_size,
            eprosima::fastrtps::rtps::LocatorsIterator* destination_locators_begin,
            eprosima::fastrtps::rtps::LocatorsIterator* destination_locators_end,
            const std::chrono::steady_clock::time_point& timeout) override;

  void receive(eprosima::fastdds::rtps::TransportReceiverInterface* next_receiver,
               const eprosima::fastrtps::rtps::octet* receive_buffer, std::uint32_t receive_buffer_size,
               const eprosima::fastrtps::rtps::Locator_t& local_locator,
               const eprosima::fastrtps::rtps::Locator_t& remote_locator) override;

 private:
  struct Pending {
    std::int64_t leave_ns;
    eprosima::fastrtps::rtps::Locator_t destination;
    std::shared_ptr<const std::vector<eprosima::fastrtps::rtps::octet>> datagram;
  };

  bool crosses_link(const eprosima::fastrtps::rtps::Locator_t& destination) const;
  void run();

  LinkEmulationTransportDescriptor descriptor_;
  const bool emulating_;
  std::unique_ptr<eprosima::fastdds::rtps::TransportInterface> own_udp_;  // the emulation thread's
  eprosima::fastdds::rtps::SendResourceList own_senders_;                  // transport and socket
  std::set<eprosima::fastrtps::rtps::Locator_t> opened_;  // emulation thread only
  std::mutex mutex_;
  std::condition_variable wake_;
  LinkModel model_;                 // guarded by mutex_
  std::deque<Pending> pending_;     // guarded by mutex_; leave times never decrease
  bool stop_ = false;               // guarded by mutex_
  std::thread thread_;
};

}  // namespace mav::runtime
