#include "topic_recorder.hpp"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <iostream>
#include <map>
#include <mutex>
#include <span>
#include <thread>
#include <vector>

#include "mav_introspection/idl_schema.hpp"
#include "mav_mcap/writer.hpp"
#include "mav_recorder/topic_patterns.hpp"

namespace mav::recorder {

namespace {

/// "sensor_msgs::msg::Image" -> "sensor_msgs/msg/Image" (the schema name ROS 2 tools expect).
std::string ros_type_name(const std::string& idl_name) {
  std::string out;
  for (std::size_t i = 0; i < idl_name.size(); ++i) {
    if (idl_name.compare(i, 2, "::") == 0) {
      out += '/';
      ++i;
    } else {
      out += idl_name[i];
    }
  }
  return out;
}

/// A sample waiting for the writer thread.
struct Pending {
  std::uint16_t channel = 0;
  std::uint32_t sequence = 0;
  std::vector<std::uint8_t> cdr;
  runtime::ReceiveInfo info;
};

/// Buffers handed back by the writer thread for the next samples: a fresh allocation of a
/// megabyte-sized image is page faults and zeroing, the larger part of a recording's cost.
/// Small and large buffers are kept apart so a small sample never takes (and pins) a large one.
class BufferPool {
 public:
  std::vector<std::uint8_t> take(std::size_t size) {
    auto& pool = size > kSmallBytes ? large_ : small_;
    if (pool.empty()) return {};
    std::vector<std::uint8_t> b = std::move(pool.back());
    pool.pop_back();
    return b;
  }
  void give(std::vector<std::uint8_t>&& b) {
    auto& pool = b.capacity() > kSmallBytes ? large_ : small_;
    if (pool.size() < (b.capacity() > kSmallBytes ? kMaxLarge : kMaxSmall)) pool.push_back(std::move(b));
  }

 private:
  static constexpr std::size_t kSmallBytes = 64 * 1024, kMaxSmall = 512, kMaxLarge = 24;
  std::vector<std::vector<std::uint8_t>> small_, large_;
};

}  // namespace

struct TopicRecorder::Impl {
  Impl(const RecorderOptions& o, runtime::Participant& p)
      : options(o), participant(p), schemas(introspection::SchemaSet::from_embedded()) {
    options.validate();
    mcap::WriterOptions wo;
    wo.compression = options.compression;
    writer = std::make_unique<mcap::Writer>(wo);
    max_queued_bytes = static_cast<std::size_t>(options.max_queue_mib * 1024.0 * 1024.0);
    wake_bytes = std::min<std::size_t>(kWakeBytes, max_queued_bytes / 4);
  }

  void subscribe(const std::string& topic, const std::string& type_name) {
    const introspection::StructType* type = schemas.find_struct(type_name);
    const bool keyed = type != nullptr && schemas.has_key(type_name);
    std::uint16_t channel = 0;
    {
      std::lock_guard<std::mutex> lock(writer_mutex);
      std::uint16_t schema = 0;
      if (type != nullptr) {
        const std::string idl_name = introspection::idl_name_from_dds(type_name);
        auto it = schema_ids.find(idl_name);
        if (it == schema_ids.end()) {
          const std::string idl = schemas.idl_text_for(*type);
          it = schema_ids.emplace(idl_name, writer->add_schema(ros_type_name(idl_name), "ros2idl", std::string_view(idl)))
                   .first;
        }
        schema = it->second;
      } else {
        participant.log().warn() << "record: topic " << topic << ": type " << type_name
                                 << " is not in the project's IDL; recorded without a schema";
      }
      channel = writer->add_channel(schema, ros_topic_name(topic), "cdr",
                                    {{"dds_topic", topic}, {"dds_type", type_name}, {"keyed", keyed ? "true" : "false"}});
    }
    {
      std::lock_guard<std::mutex> lock(queue_mutex);
      counts[topic] = 0;
    }
    // Best effort with a deep history: matches every writer (reliable or not) and loses
    // nothing the transport delivers while the writer thread is busy.
    readers[topic] = participant.create_raw_view_reader(
        type_name, keyed, topic, "record",
        [this, channel, topic](std::span<const std::uint8_t> cdr, const runtime::ReceiveInfo& info) {
          std::lock_guard<std::mutex> lock(queue_mutex);
          if (queued_bytes + cdr.size() > max_queued_bytes) {
            ++dropped;
            return;
          }
          queued_bytes += cdr.size();
          std::vector<std::uint8_t> bytes = pool.take(cdr.size());
          bytes.assign(cdr.begin(), cdr.end());
          queue.push_back({channel, sequences[channel]++, std::move(bytes), info});
          ++counts[topic];
          // The writer thread wakes on its period, not per sample: ~1800 samples a second, each
          // waking it, cost a third of the recorder's CPU in futex and context switches.
          if (queued_bytes >= wake_bytes) queue_cv.notify_one();
        });
  }

  void drain(std::stop_token stop) {
    std::deque<Pending> batch;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(queue_mutex);
        queue_cv.wait_for(lock, kDrainPeriod, [&] { return stop.stop_requested() || queued_bytes >= wake_bytes; });
        if (queue.empty()) {
          if (stop.stop_requested()) return;
          continue;
        }
        batch.swap(queue);
        queued_bytes = 0;
      }
      {
        std::lock_guard<std::mutex> lock(writer_mutex);
        for (const Pending& p : batch) {
          writer->write_message(p.channel, p.sequence, static_cast<std::uint64_t>(p.info.receive_t_ns),
                                static_cast<std::uint64_t>(p.info.source_t_ns), p.cdr);
        }
        file_bytes_written = writer->stats().file_bytes;
      }
      std::lock_guard<std::mutex> qlock(queue_mutex);
      for (Pending& p : batch) pool.give(std::move(p.cdr));
      batch.clear();
      file_bytes = file_bytes_written;
    }
  }

  RecorderOptions options;
  runtime::Participant& participant;
  introspection::SchemaSet schemas;
  std::unique_ptr<mcap::Writer> writer;
  std::mutex writer_mutex;  // the MCAP writer
  std::map<std::string, std::uint16_t> schema_ids;
  std::map<std::string, std::shared_ptr<runtime::detail::ReaderCore>> readers;  // discover()/finish() only
  mutable std::mutex queue_mutex;
  std::condition_variable queue_cv;
  std::deque<Pending> queue;
  BufferPool pool;  // under queue_mutex
  std::size_t queued_bytes = 0, max_queued_bytes = 0;
  // The writer thread drains the queue every kDrainPeriod, or at once when wake_bytes are queued
  // (a burst: a few depth maps), so a 20 ms batch is written per wake-up.
  static constexpr std::chrono::milliseconds kDrainPeriod{20};
  static constexpr std::size_t kWakeBytes = 4u << 20;
  std::size_t wake_bytes = kWakeBytes;
  std::uint64_t file_bytes_written = 0;  // the writer thread's
  std::map<std::uint16_t, std::uint32_t> sequences;
  std::map<std::string, std::uint64_t> counts;
  std::uint64_t dropped = 0, file_bytes = 0;
  bool finished = false;
  std::jthread worker;
};

TopicRecorder::TopicRecorder(const RecorderOptions& options, runtime::Participant& participant)
    : impl_(std::make_unique<Impl>(options, participant)) {}

TopicRecorder::~TopicRecorder() {
  try {
    finish();
  } catch (const std::exception& e) {
    std::cerr << "record: " << impl_->options.out_path << " not closed cleanly: " << e.what() << std::endl;
  }
}

void TopicRecorder::open() {
  impl_->writer->open(impl_->options.out_path);
  impl_->worker = std::jthread([this](std::stop_token stop) { impl_->drain(stop); });
}

void TopicRecorder::discover() {
  if (impl_->finished) return;
  for (const runtime::DiscoveredTopic& t : impl_->participant.discovered_topics()) {
    if (t.writers == 0 || impl_->readers.count(t.topic) || !topic_selected(impl_->options.topics, t.topic)) continue;
    impl_->subscribe(t.topic, t.type_name);
  }
}

void TopicRecorder::flush() {
  std::lock_guard<std::mutex> lock(impl_->writer_mutex);
  if (impl_->writer->is_open()) impl_->writer->flush_chunk();
}

void TopicRecorder::finish() {
  if (impl_->finished) return;
  impl_->finished = true;
  impl_->readers.clear();  // no callback runs after this
  impl_->worker.request_stop();
  impl_->queue_cv.notify_all();
  if (impl_->worker.joinable()) impl_->worker.join();
  std::lock_guard<std::mutex> lock(impl_->writer_mutex);
  impl_->writer->close();
}

nlohmann::ordered_json TopicRecorder::summary() const {
  std::lock_guard<std::mutex> wlock(impl_->writer_mutex);
  std::lock_guard<std::mutex> lock(impl_->queue_mutex);
  nlohmann::ordered_json topics = nlohmann::ordered_json::object();
  for (const auto& [topic, n] : impl_->counts) topics[ros_topic_name(topic)] = n;
  const mcap::WriterStats& ws = impl_->writer->stats();
  return {{"file", impl_->options.out_path}, {"messages", ws.message_count},
          {"topics", topics},                {"dropped", impl_->dropped},
          {"chunks", ws.chunk_count},        {"uncompressed_bytes", ws.uncompressed_bytes},
          {"file_bytes", ws.file_bytes},     {"compression", impl_->options.compression}};
}

std::string TopicRecorder::progress_line() const {
  std::lock_guard<std::mutex> lock(impl_->queue_mutex);
  std::uint64_t n = 0;
  for (const auto& [topic, c] : impl_->counts) n += c;
  char line[200];
  std::snprintf(line, sizeof line, "recording: %llu messages on %zu topics, %.1f MB written, %llu dropped",
                static_cast<unsigned long long>(n), impl_->counts.size(), 1e-6 * static_cast<double>(impl_->file_bytes),
                static_cast<unsigned long long>(impl_->dropped));
  return line;
}

}  // namespace mav::recorder
