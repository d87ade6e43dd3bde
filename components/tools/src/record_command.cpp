// `mav record`: every selected topic of the domain into an MCAP file, the CDR bytes exactly as
// they came off the wire. Topics are discovered while recording (a component started later is
// recorded from its first sample on). Each topic's schema is its IDL ("ros2idl": the IDL files
// that define the type, dependencies first), named like a ROS 2 type ("sensor_msgs/msg/Image").
//
// Threads: DDS callbacks only queue the bytes; one writer thread owns the MCAP writer's data
// path (the main thread adds channels and closes chunks under the same lock). A chunk is closed
// at least every second, so a recorder killed with SIGKILL loses at most that second.
#include "record_command.hpp"

#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <condition_variable>
#include <deque>
#include <iostream>
#include <map>
#include <mutex>
#include <thread>

#include "bag_topics.hpp"
#include "mav_introspection/idl_schema.hpp"
#include "mav_mcap/writer.hpp"
#include "stop_signal.hpp"
#include "tool_participant.hpp"

namespace mav::tools {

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

double process_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

/// A sample waiting for the writer thread.
struct Pending {
  std::uint16_t channel = 0;
  std::uint32_t sequence = 0;
  runtime::RawSample sample;
};

class Recorder {
 public:
  Recorder(const RecordFlags& flags, runtime::Participant& participant)
      : flags_(flags), participant_(participant), schemas_(introspection::SchemaSet::from_embedded()) {
    mcap::WriterOptions wo;
    wo.compression = flags.compression;
    writer_ = std::make_unique<mcap::Writer>(wo);  // validates the options
  }

  void open() {
    writer_->open(flags_.out);
    worker_ = std::jthread([this](std::stop_token stop) { drain(stop); });
  }

  /// Subscribes to every selected topic discovery announced that is not recorded yet.
  void discover() {
    for (const runtime::DiscoveredTopic& t : participant_.discovered_topics()) {
      if (t.writers == 0 || readers_.count(t.topic) || !topic_selected(flags_.topics, t.topic)) continue;
      subscribe(t.topic, t.type_name);
    }
  }

  /// Closes the current chunk (called every second), so the file on disk is at most 1 s behind.
  void flush() {
    std::lock_guard<std::mutex> lock(writer_mutex_);
    writer_->flush_chunk();
  }

  /// Unsubscribes, writes what is queued, then the summary and footer.
  void finish() {
    readers_.clear();  // no callback runs after this
    worker_.request_stop();
    queue_cv_.notify_all();
    if (worker_.joinable()) worker_.join();
    std::lock_guard<std::mutex> lock(writer_mutex_);
    writer_->close();
  }

  nlohmann::ordered_json summary(double wall_s, double cpu_s) const {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    nlohmann::ordered_json topics = nlohmann::ordered_json::object();
    for (const auto& [topic, n] : counts_) topics[ros_topic_name(topic)] = n;
    const mcap::WriterStats& ws = writer_->stats();
    return {{"file", flags_.out},
            {"duration_s", wall_s},
            {"messages", ws.message_count},
            {"topics", topics},
            {"dropped", dropped_},
            {"chunks", ws.chunk_count},
            {"uncompressed_bytes", ws.uncompressed_bytes},
            {"file_bytes", ws.file_bytes},
            {"compression", flags_.compression},
            {"cpu_percent_of_one_core", wall_s > 0 ? 100.0 * cpu_s / wall_s : 0.0}};
  }

  std::string progress_line(double t_s) const {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    std::uint64_t n = 0;
    for (const auto& [topic, c] : counts_) n += c;
    char line[200];
    std::snprintf(line, sizeof line, "recording %.0f s: %llu messages on %zu topics, %.1f MB written, %llu dropped", t_s,
                  static_cast<unsigned long long>(n), counts_.size(), 1e-6 * static_cast<double>(file_bytes_),
                  static_cast<unsigned long long>(dropped_));
    return line;
  }

 private:
  void subscribe(const std::string& topic, const std::string& type_name) {
    const introspection::StructType* type = schemas_.find_struct(type_name);
    const bool keyed = type != nullptr && schemas_.has_key(type_name);
    std::uint16_t channel = 0;
    {
      std::lock_guard<std::mutex> lock(writer_mutex_);
      std::uint16_t schema = 0;
      if (type != nullptr) {
        const std::string idl_name = introspection::idl_name_from_dds(type_name);
        auto it = schema_ids_.find(idl_name);
        if (it == schema_ids_.end()) {
          it = schema_ids_
                   .emplace(idl_name, writer_->add_schema(ros_type_name(idl_name), "ros2idl",
                                                          std::string_view(schemas_.idl_text_for(*type))))
                   .first;
        }
        schema = it->second;
      } else {
        std::cerr << "record: topic " << topic << ": type " << type_name
                  << " is not in the project's IDL; recorded without a schema" << std::endl;
      }
      channel = writer_->add_channel(schema, ros_topic_name(topic), "cdr",
                                     {{"dds_topic", topic}, {"dds_type", type_name}, {"keyed", keyed ? "true" : "false"}});
    }
    {
      std::lock_guard<std::mutex> lock(queue_mutex_);
      counts_[topic] = 0;
    }
    // Best effort with a deep history: matches every writer (reliable or not) and loses
    // nothing the transport delivers while the writer thread is busy.
    readers_[topic] = participant_.create_raw_reader(
        type_name, keyed, topic, "sensor_record", [this, channel, topic](const runtime::RawSample& s) {
          std::lock_guard<std::mutex> lock(queue_mutex_);
          if (queued_bytes_ + s.cdr.size() > kMaxQueuedBytes) {
            ++dropped_;
            return;
          }
          queued_bytes_ += s.cdr.size();
          queue_.push_back({channel, sequences_[channel]++, s});
          ++counts_[topic];
          queue_cv_.notify_one();
        });
  }

  void drain(std::stop_token stop) {
    std::deque<Pending> batch;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(queue_mutex_);
        queue_cv_.wait(lock, [&] { return stop.stop_requested() || !queue_.empty(); });
        if (queue_.empty() && stop.stop_requested()) return;
        batch.swap(queue_);
        queued_bytes_ = 0;
      }
      std::lock_guard<std::mutex> lock(writer_mutex_);
      for (const Pending& p : batch) {
        writer_->write_message(p.channel, p.sequence, static_cast<std::uint64_t>(p.sample.info.receive_t_ns),
                               static_cast<std::uint64_t>(p.sample.info.source_t_ns), p.sample.cdr);
      }
      batch.clear();
      std::lock_guard<std::mutex> qlock(queue_mutex_);
      file_bytes_ = writer_->stats().file_bytes;
    }
  }

  /// A writer thread that cannot keep up drops instead of growing without end (counted).
  static constexpr std::size_t kMaxQueuedBytes = std::size_t{512} << 20;

  const RecordFlags& flags_;
  runtime::Participant& participant_;
  introspection::SchemaSet schemas_;
  std::unique_ptr<mcap::Writer> writer_;
  std::mutex writer_mutex_;  // the MCAP writer
  std::map<std::string, std::uint16_t> schema_ids_;
  std::map<std::string, std::shared_ptr<runtime::detail::ReaderCore>> readers_;  // main thread only
  mutable std::mutex queue_mutex_;
  std::condition_variable queue_cv_;
  std::deque<Pending> queue_;
  std::size_t queued_bytes_ = 0;
  std::map<std::uint16_t, std::uint32_t> sequences_;
  std::map<std::string, std::uint64_t> counts_;
  std::uint64_t dropped_ = 0;
  std::uint64_t file_bytes_ = 0;
  std::jthread worker_;
};

}  // namespace

int run_record(const RecordFlags& flags) {
  StopSignal stop;  // before any DDS thread
  ToolParticipant tool(flags.dds, "record");
  Recorder recorder(flags, *tool.participant);
  // Discovery first, so a pattern that matches nothing is refused before a file is made.
  if (flags.wait_s > 0.0 &&
      stop.run(std::chrono::milliseconds(100), std::chrono::duration<double>(flags.wait_s), [] { return true; })) {
    return 0;  // stopped before recording anything: no file
  }
  std::vector<std::string> present;
  for (const auto& t : tool.participant->discovered_topics()) {
    if (t.writers > 0) present.push_back(t.topic);
  }
  if (const auto unmatched = unmatched_patterns(flags.topics, present); flags.wait_s > 0.0 && !unmatched.empty()) {
    std::cerr << "record: " << describe_unmatched(unmatched, present) << " (domain " << flags.dds.domain_id << ", "
              << flags.dds.transport << ")" << std::endl;
    return 2;
  }
  recorder.open();
  recorder.discover();
  const auto start = std::chrono::steady_clock::now();
  const double cpu_start = process_cpu_s();
  auto last_flush = start, last_progress = start;
  stop.run(std::chrono::milliseconds(200), std::chrono::duration<double>(flags.duration_s), [&] {
    recorder.discover();
    const auto now = std::chrono::steady_clock::now();
    if (now - last_flush >= std::chrono::seconds(1)) {
      recorder.flush();
      last_flush = now;
    }
    if (!flags.json && now - last_progress >= std::chrono::seconds(5)) {
      std::cerr << recorder.progress_line(std::chrono::duration<double>(now - start).count()) << std::endl;
      last_progress = now;
    }
    return true;
  });
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  recorder.finish();
  const nlohmann::ordered_json s = recorder.summary(wall_s, process_cpu_s() - cpu_start);
  if (flags.json) {
    std::cout << s.dump(2) << std::endl;
  } else {
    std::cout << "recorded " << s["messages"].get<std::uint64_t>() << " messages on " << s["topics"].size()
              << " topics in " << wall_s << " s to " << flags.out << " (" << s["file_bytes"].get<std::uint64_t>()
              << " bytes, " << s["dropped"].get<std::uint64_t>() << " dropped)" << std::endl;
  }
  return 0;
}

void register_record_command(CLI::App& app) {
  auto flags = std::make_shared<RecordFlags>();
  CLI::App* c = app.add_subcommand("record", "record topics of the domain into an MCAP file (Foxglove, ros2 bag)");
  add_dds_flags(*c, flags->dds);
  c->add_option("--out", flags->out, "the MCAP file to write")->required();
  c->add_option("--topics", flags->topics,
                "topics to record: shell patterns on the ROS 2 or DDS name, e.g. '/mav1/camera/*' (default: all)");
  c->add_option("--duration", flags->duration_s, "seconds to record (default: until Ctrl-C)")
      ->check(CLI::Range(0.0, 1e6));
  c->add_option("--wait", flags->wait_s, "seconds of discovery before the patterns are checked (0: no check, record what appears)")
      ->check(CLI::Range(0.0, 60.0))
      ->capture_default_str();
  c->add_option("--compression", flags->compression, "chunk compression")
      ->check(CLI::IsMember({"zstd", "lz4", "none"}))
      ->capture_default_str();
  c->add_flag("--json", flags->json, "machine-readable summary on stdout");
  c->final_callback([flags] { throw CLI::RuntimeError(run_record(*flags)); });
}

}  // namespace mav::tools
