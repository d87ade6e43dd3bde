// `mav record`: every selected topic of the domain into an MCAP file, with the recorder the
// mav_recorder component runs (components/recorder/node/topic_recorder.hpp): the CDR bytes as
// they came off the wire, topics discovered while recording, a chunk closed every second.
#include "record_command.hpp"

#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <iostream>

#include "mav_recorder/topic_patterns.hpp"
#include "stop_signal.hpp"
#include "tool_participant.hpp"
#include "topic_recorder.hpp"

namespace mav::tools {

namespace {

double process_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

}  // namespace

int run_record(const RecordFlags& flags) {
  StopSignal stop;  // before any DDS thread
  ToolParticipant tool(flags.dds, "record");
  recorder::RecorderOptions options;
  options.out_path = flags.out;
  options.topics = flags.topics;
  options.compression = flags.compression;
  recorder::TopicRecorder rec(options, *tool.participant);
  // Discovery first, so a pattern that matches nothing is refused before a file is made.
  if (flags.wait_s > 0.0 &&
      stop.run(std::chrono::milliseconds(100), std::chrono::duration<double>(flags.wait_s), [] { return true; })) {
    return 0;  // stopped before recording anything: no file
  }
  std::vector<std::string> present;
  for (const auto& t : tool.participant->discovered_topics()) {
    if (t.writers > 0) present.push_back(t.topic);
  }
  if (const auto unmatched = recorder::unmatched_patterns(flags.topics, present); flags.wait_s > 0.0 && !unmatched.empty()) {
    std::cerr << "record: " << recorder::describe_unmatched(unmatched, present) << " (domain " << flags.dds.domain_id << ", "
              << flags.dds.transport << ")" << std::endl;
    return 2;
  }
  rec.open();
  rec.discover();
  const auto start = std::chrono::steady_clock::now();
  const double cpu_start = process_cpu_s();
  auto last_flush = start, last_progress = start;
  stop.run(std::chrono::milliseconds(200), std::chrono::duration<double>(flags.duration_s), [&] {
    rec.discover();
    const auto now = std::chrono::steady_clock::now();
    if (now - last_flush >= std::chrono::seconds(1)) {
      rec.flush();
      last_flush = now;
    }
    if (!flags.json && now - last_progress >= std::chrono::seconds(5)) {
      std::cerr << rec.progress_line() << " (" << static_cast<int>(std::chrono::duration<double>(now - start).count())
                << " s)" << std::endl;
      last_progress = now;
    }
    return true;
  });
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  rec.finish();
  nlohmann::ordered_json s = rec.summary();
  s["duration_s"] = wall_s;
  s["cpu_percent_of_one_core"] = wall_s > 0 ? 100.0 * (process_cpu_s() - cpu_start) / wall_s : 0.0;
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
