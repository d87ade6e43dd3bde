#include "mav_runtime/sharded_pubsub.hpp"

#include <chrono>

namespace mav::runtime {

std::string shard_topic(const std::string& topic) { return topic + "_fec"; }

namespace detail {

namespace {

/// Where a writer's frame ids start: a restarted writer must not reuse the ids its previous run
/// left in a reader's assembler.
std::uint32_t first_frame_id() {
  const auto t = std::chrono::steady_clock::now().time_since_epoch().count();
  return static_cast<std::uint32_t>(static_cast<std::uint64_t>(t) * 2654435761u >> 7);
}

std::optional<std::string> check_shard(const msg::FrameShard& s) {
  if (s.data_shards() == 0 || s.total_shards() < s.data_shards()) return "shard counts k " + std::to_string(s.data_shards()) + ", n " + std::to_string(s.total_shards());
  if (s.shard_index() >= s.total_shards()) return "shard index " + std::to_string(s.shard_index()) + " of " + std::to_string(s.total_shards());
  const std::uint64_t expected = (static_cast<std::uint64_t>(s.frame_bytes()) + s.data_shards() - 1) / s.data_shards();
  if (s.payload().size() != expected)
    return "payload of " + std::to_string(s.payload().size()) + " B, expected " + std::to_string(expected);
  return std::nullopt;
}

}  // namespace

ShardWriter::ShardWriter(Participant& participant, const std::string& topic, const std::string& profile,
                         const link_fec::FecOptions& fec)
    : shards_(make_publisher<msg::FrameShardPubSubType>(participant, shard_topic(topic), profile)),
      encoder_(fec),
      next_frame_id_(first_frame_id()),
      frames_sent_(participant.counters().get(shard_topic(topic) + ".frames_sent")) {}

bool ShardWriter::write(const std::uint8_t* bytes, std::size_t size) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::vector<link_fec::Shard> pieces = encoder_.encode(next_frame_id_++, bytes, size);
  bool all = true;
  msg::FrameShard m;
  for (const link_fec::Shard& p : pieces) {
    m.frame_id(p.frame_id);
    m.shard_index(p.index);
    m.data_shards(p.data_shards);
    m.total_shards(p.total_shards);
    m.frame_bytes(p.frame_bytes);
    m.payload(p.payload);
    all = shards_.publish(m) && all;
  }
  ++frames_sent_;
  return all;
}

struct ShardReader::State {
  std::mutex mutex;
  link_fec::FrameAssembler assembler;
  FrameHandler handler;
  std::deque<std::pair<std::uint32_t, std::int64_t>> first_source_t_ns;  ///< frame id -> its earliest shard
  link_fec::FrameAssembler::Counters reported{};
  std::atomic<std::uint64_t>& completed;
  std::atomic<std::uint64_t>& recovered;
  std::atomic<std::uint64_t>& abandoned;
  std::atomic<std::uint64_t>& rejected;

  State(Participant& p, const std::string& topic, FrameHandler h, link_fec::FrameAssembler::Options o)
      : assembler(o),
        handler(std::move(h)),
        completed(p.counters().get(shard_topic(topic) + ".frames_completed")),
        recovered(p.counters().get(shard_topic(topic) + ".frames_recovered")),
        abandoned(p.counters().get(shard_topic(topic) + ".frames_abandoned")),
        rejected(p.counters().get(shard_topic(topic) + ".shards_rejected")) {}

  std::int64_t earliest_source(std::uint32_t frame_id, std::int64_t source_t_ns) {
    for (auto& [id, t] : first_source_t_ns) {
      if (id == frame_id) return t = std::min(t, source_t_ns);
    }
    first_source_t_ns.emplace_back(frame_id, source_t_ns);
    if (first_source_t_ns.size() > 64) first_source_t_ns.pop_front();
    return source_t_ns;
  }

  void publish_counters() {
    const auto& c = assembler.counters();
    completed += c.frames_completed - reported.frames_completed;
    recovered += c.frames_recovered - reported.frames_recovered;
    abandoned += c.frames_abandoned - reported.frames_abandoned;
    rejected += c.shards_rejected - reported.shards_rejected;
    reported = c;
  }
};

ShardReader::ShardReader(Participant& participant, const std::string& topic, const std::string& profile,
                         FrameHandler handler, link_fec::FrameAssembler::Options assembly)
    : state_(std::make_shared<State>(participant, topic, std::move(handler), assembly)) {
  shards_ = make_subscriber<msg::FrameShardPubSubType>(
      participant, shard_topic(topic), profile,
      [state = state_](const msg::FrameShard& m, const ReceiveInfo& info) {
        link_fec::Shard s;
        s.frame_id = m.frame_id();
        s.index = m.shard_index();
        s.data_shards = m.data_shards();
        s.total_shards = m.total_shards();
        s.frame_bytes = m.frame_bytes();
        s.payload = m.payload();
        std::optional<std::vector<std::uint8_t>> frame;
        ReceiveInfo frame_info = info;
        {
          std::lock_guard<std::mutex> lock(state->mutex);
          frame_info.source_t_ns = state->earliest_source(s.frame_id, info.source_t_ns);
          frame = state->assembler.add(s);
          state->publish_counters();
        }
        if (frame) state->handler(*frame, frame_info);
      },
      check_shard);
}

}  // namespace detail

}  // namespace mav::runtime
