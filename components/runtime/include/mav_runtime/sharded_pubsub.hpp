#pragma once
// Large samples across the radio link as erasure-coded shards (the lossy-link issue).
//   auto pub = make_sharded_publisher<sensor_msgs::msg::CompressedImagePubSubType>(p, topic, "video_fec");
//   auto sub = make_sharded_subscriber<sensor_msgs::msg::CompressedImagePubSubType>(p, topic, "video_fec",
//       [](const sensor_msgs::msg::CompressedImage& m, const ReceiveInfo&) { ... });
// A 50 kB JPEG sent as one DDS sample crosses a 1400 B MTU radio as ~38 fragments and arrives
// only if all of them do: 0.9^38 = 1.8 % of frames at 10 % loss, and retransmitting (reliable
// QoS) costs a round trip per repair and link rate the video does not have to spare. Here the
// sample's CDR bytes are cut into k data shards plus m parity shards (link_fec/frame_fec.hpp),
// each its own best-effort FrameShard sample on `<topic>_fec`, a datagram under the MTU; any k
// of the k + m give the sample back, with no round trip. The subscriber delivers each sample
// once, as soon as it is decodable; frames that never become decodable are dropped (bounded
// memory: only a few frames are assembled at once, the oldest incomplete one is abandoned).
// Counters (the participant's, so they reach the heartbeat): <topic>_fec.frames_sent,
// .frames_completed, .frames_recovered (needed parity), .frames_abandoned, .shards_rejected,
// .frames_rejected (did not deserialize, or the validator refused it).
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstring>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "mav_link_fec/frame_fec.hpp"
#include "mav_runtime/pubsub.hpp"
#include "mav_systemPubSubTypes.h"

namespace mav::runtime {

/// The topic the shards of `topic` travel on.
std::string shard_topic(const std::string& topic);

namespace detail {

/// Cuts byte frames into shards and writes them, one FrameShard sample each.
class ShardWriter {
 public:
  ShardWriter(Participant& participant, const std::string& topic, const std::string& profile,
              const link_fec::FecOptions& fec);
  /// True when every shard was accepted by DDS.
  bool write(const std::uint8_t* bytes, std::size_t size);
  std::size_t matched_readers() const { return shards_.matched_subscribers(); }
  const std::string& topic() const { return shards_.topic(); }

 private:
  std::mutex mutex_;
  Publisher<msg::FrameShardPubSubType> shards_;
  link_fec::FrameEncoder encoder_;
  std::uint32_t next_frame_id_;
  std::atomic<std::uint64_t>& frames_sent_;
};

/// Collects shards into byte frames and hands each decodable frame over once.
class ShardReader {
 public:
  using FrameHandler = std::function<void(const std::vector<std::uint8_t>& bytes, const ReceiveInfo& info)>;
  ShardReader(Participant& participant, const std::string& topic, const std::string& profile, FrameHandler handler,
              link_fec::FrameAssembler::Options assembly = {});
  std::size_t matched_writers() const { return shards_.matched_publishers(); }
  /// Stops delivery: after reset() returns the handler is not running and will not run again.
  void reset() { shards_.reset(); }

 private:
  struct State;
  std::shared_ptr<State> state_;
  Subscriber<msg::FrameShardPubSubType> shards_;
};

}  // namespace detail

template <class PubSubT>
class ShardedPublisher {
 public:
  using Message = typename PubSubT::type;
  ShardedPublisher() = default;
  explicit ShardedPublisher(std::shared_ptr<detail::ShardWriter> writer) : writer_(std::move(writer)) {}

  /// False when the sample did not serialize or DDS refused a shard. With no subscriber matched
  /// nothing is serialized or encoded (the sensors offer the shards on every flight; only a
  /// base station across a radio reads them).
  bool publish(const Message& message) {
    if (!writer_) return false;
    if (writer_->matched_readers() == 0) return true;
    PubSubT type;
    auto* data = const_cast<Message*>(&message);  // TopicDataType's interface is not const; it only reads
    eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(data)());
    if (!type.serialize(data, &payload)) return false;
    return writer_->write(payload.data, payload.length);
  }
  std::size_t matched_subscribers() const { return writer_ ? writer_->matched_readers() : 0; }
  bool wait_for_subscribers(std::size_t count, std::chrono::milliseconds timeout) const {
    return detail::wait_for_matches([this] { return matched_subscribers(); }, count, timeout);
  }
  explicit operator bool() const { return static_cast<bool>(writer_); }

 private:
  std::shared_ptr<detail::ShardWriter> writer_;
};

template <class PubSubT>
class ShardedSubscriber {
 public:
  ShardedSubscriber() = default;
  explicit ShardedSubscriber(std::shared_ptr<detail::ShardReader> reader) : reader_(std::move(reader)) {}
  std::size_t matched_publishers() const { return reader_ ? reader_->matched_writers() : 0; }
  bool wait_for_publishers(std::size_t count, std::chrono::milliseconds timeout) const {
    return detail::wait_for_matches([this] { return matched_publishers(); }, count, timeout);
  }
  void reset() {
    if (reader_) reader_->reset();
    reader_.reset();
  }
  explicit operator bool() const { return static_cast<bool>(reader_); }

 private:
  std::shared_ptr<detail::ShardReader> reader_;
};

template <class PubSubT>
ShardedPublisher<PubSubT> make_sharded_publisher(Participant& participant, const std::string& topic,
                                                 const std::string& profile, const link_fec::FecOptions& fec = {}) {
  return ShardedPublisher<PubSubT>(std::make_shared<detail::ShardWriter>(participant, topic, profile, fec));
}

/// `callback` and `validator` as make_subscriber's; the ReceiveInfo's source time is the
/// earliest source timestamp among the frame's shards (when its first shard was written), the
/// receive time when it became decodable.
template <class PubSubT>
ShardedSubscriber<PubSubT> make_sharded_subscriber(Participant& participant, const std::string& topic,
                                                   const std::string& profile,
                                                   typename Subscriber<PubSubT>::Callback callback,
                                                   typename Subscriber<PubSubT>::Validator validator = {},
                                                   link_fec::FrameAssembler::Options assembly = {}) {
  using Message = typename PubSubT::type;
  auto& rejected = participant.counters().get(shard_topic(topic) + ".frames_rejected");
  auto& log = participant.log();
  const std::string name = topic;
  detail::ShardReader::FrameHandler handler = [cb = std::move(callback), v = std::move(validator), &rejected, &log,
                                               name](const std::vector<std::uint8_t>& bytes, const ReceiveInfo& info) {
    PubSubT type;
    eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
    std::memcpy(payload.data, bytes.data(), bytes.size());
    payload.length = static_cast<std::uint32_t>(bytes.size());
    Message m;
    bool ok = false;
    try {
      ok = type.deserialize(&payload, &m);
    } catch (const std::exception&) {
      ok = false;  // fastcdr throws on a truncated buffer
    }
    if (!ok) {
      if (rejected.fetch_add(1) % 100 == 0) log.warn() << name << ": a reassembled frame did not deserialize";
      return;
    }
    if (v) {
      if (const auto reason = v(m)) {
        if (rejected.fetch_add(1) % 100 == 0) log.warn() << name << ": rejected a frame: " << *reason;
        return;
      }
    }
    cb(m, info);
  };
  return ShardedSubscriber<PubSubT>(
      std::make_shared<detail::ShardReader>(participant, topic, profile, std::move(handler), assembly));
}

}  // namespace mav::runtime
