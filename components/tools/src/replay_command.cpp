// `mav replay FILE.mcap`: the recorded messages back onto DDS, byte for byte, at their original
// timing (log time, scaled by --rate), so a component can run again on a recorded flight.
//
// Each channel gets one raw writer with the "replay" QoS profile (reliable, transient-local, a
// 200 ms offered deadline: it matches whatever readers the topic's consumers have). A damaged
// file is replayed up to the damage, which is reported with its byte offset.
#include "replay_command.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <iostream>
#include <map>
#include <thread>

#include "mav_recorder/topic_patterns.hpp"
#include "mav_evaluation/percentiles.hpp"
#include "mav_introspection/idl_schema.hpp"
#include "mav_mcap/reader.hpp"
#include "mav_runtime/raw_pubsub.hpp"
#include "stop_signal.hpp"

namespace mav::tools {

namespace {

std::string metadata_or(const mcap::Channel& c, const std::string& key, const std::string& fallback) {
  const auto it = c.metadata.find(key);
  return it == c.metadata.end() ? fallback : it->second;
}

/// The DDS topic and type of a channel: from the metadata mav record writes, else from the
/// ROS 2 conventions (topic "/a/b" is "rt/a/b"; schema "pkg/msg/T" is type "pkg::msg::dds_::T_").
struct ChannelTarget {
  std::string topic, type;
  bool keyed = false;
};

ChannelTarget target_of(const mcap::Channel& c, const mcap::Schema* schema, const introspection::SchemaSet& schemas) {
  ChannelTarget t;
  t.topic = metadata_or(c, "dds_topic", c.topic.rfind('/', 0) == 0 ? "rt" + c.topic : c.topic);
  std::string type = metadata_or(c, "dds_type", "");
  if (type.empty() && schema != nullptr) type = introspection::dds_name_from_idl(introspection::idl_name_from_dds(schema->name));
  t.type = type;
  const std::string keyed = metadata_or(c, "keyed", "");
  t.keyed = keyed.empty() ? (schemas.find_struct(type) != nullptr && schemas.has_key(type)) : keyed == "true";
  return t;
}

void print_issues(const std::vector<mcap::ReadError>& issues) {
  for (const auto& e : issues) std::cerr << "replay: " << e.what() << std::endl;
}

}  // namespace

int run_replay(const ReplayFlags& flags) {
  StopSignal stop;  // before any DDS thread
  mcap::Reader reader;
  reader.open(flags.file);
  const auto schemas = introspection::SchemaSet::from_embedded();

  // The channels: from the summary, or (a recording cut short) from a pass over the file.
  std::map<std::uint16_t, std::pair<mcap::Channel, const mcap::Schema*>> channels;
  std::map<std::uint16_t, mcap::Schema> scanned_schemas;
  if (reader.has_summary()) {
    for (const auto& [id, c] : reader.channels()) {
      const auto s = reader.schemas().find(c.schema_id);
      channels[id] = {c, s == reader.schemas().end() ? nullptr : &s->second};
    }
  } else {
    auto cursor = reader.messages(mcap::ReadOrder::kFile);
    while (const mcap::MessageView* m = cursor.next()) {
      if (channels.count(m->channel->id)) continue;
      const mcap::Schema* schema = nullptr;
      if (m->schema != nullptr) schema = &scanned_schemas.emplace(m->schema->id, *m->schema).first->second;
      channels[m->channel->id] = {*m->channel, schema};
    }
  }
  std::vector<std::string> present;
  for (const auto& [id, cs] : channels) present.push_back(target_of(cs.first, cs.second, schemas).topic);
  if (const auto unmatched = recorder::unmatched_patterns(flags.topics, present); !unmatched.empty()) {
    std::cerr << "replay: " << flags.file << ": " << recorder::describe_unmatched(unmatched, present) << std::endl;
    return 2;
  }

  ToolParticipant tool(flags.dds, "replay");
  std::map<std::uint16_t, runtime::RawPublisher> publishers;
  std::map<std::uint16_t, std::uint64_t> published;
  for (const auto& [id, cs] : channels) {
    const ChannelTarget t = target_of(cs.first, cs.second, schemas);
    if (!recorder::topic_selected(flags.topics, t.topic)) continue;
    if (t.type.empty()) {
      std::cerr << "replay: channel " << cs.first.topic << " has no DDS type (no schema, no dds_type metadata); skipped"
                << std::endl;
      continue;
    }
    publishers.emplace(id, runtime::RawPublisher(*tool.participant, t.type, t.keyed, t.topic, "replay"));
    published[id] = 0;
  }
  // Give the consumers a moment to match, so the first messages are not sent to nobody.
  if (flags.wait_s > 0.0 && stop.run(std::chrono::milliseconds(50), std::chrono::duration<double>(flags.wait_s), [&] {
        return std::any_of(publishers.begin(), publishers.end(),
                           [](const auto& p) { return p.second.matched_readers() == 0; });
      })) {
    return 0;  // stopped before the first message
  }

  std::atomic<bool> stop_requested{false}, done{false};
  std::vector<double> lateness_ms;
  std::vector<mcap::ReadError> issues = reader.open_issues();
  std::uint64_t loops = 0;
  std::thread player([&] {
    do {
      // The timing figures describe the last pass: --loop for hours must not keep every message's.
      lateness_ms.clear();
      auto cursor = reader.messages(mcap::ReadOrder::kLogTime);
      const auto start = std::chrono::steady_clock::now();
      std::uint64_t t0 = 0;
      bool first = true;
      while (!stop_requested) {
        const mcap::MessageView* m = cursor.next();
        if (m == nullptr) break;
        const auto it = publishers.find(m->channel->id);
        if (it == publishers.end()) continue;
        if (first) t0 = m->log_time_ns, first = false;
        const double offset_s = 1e-9 * static_cast<double>(m->log_time_ns - t0) / flags.rate;
        const auto due = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                     std::chrono::duration<double>(offset_s));
        std::this_thread::sleep_until(due);
        it->second.publish(m->data);
        lateness_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - due).count());
        ++published[m->channel->id];
      }
      if (loops == 0) issues.insert(issues.end(), cursor.issues().begin(), cursor.issues().end());
      ++loops;
    } while (flags.loop && !stop_requested);
    done = true;
  });
  stop.run(std::chrono::milliseconds(50), std::chrono::duration<double>(0), [&] { return !done.load(); });
  stop_requested = true;
  player.join();
  // Let reliable readers fetch the last samples before the writers go.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));

  print_issues(issues);
  std::uint64_t total = 0;
  nlohmann::ordered_json topics = nlohmann::ordered_json::object();
  for (const auto& [id, n] : published) {
    total += n;
    topics[channels[id].first.topic] = n;
  }
  const auto pct = [&](double q) { return lateness_ms.empty() ? 0.0 : evaluation::percentile(lateness_ms, q); };
  if (flags.json) {
    nlohmann::ordered_json out = {{"file", flags.file},
                                  {"messages", total},
                                  {"topics", topics},
                                  {"loops", loops},
                                  {"rate", flags.rate},
                                  {"lateness_ms", {{"p50", pct(0.5)}, {"p95", pct(0.95)}, {"max", pct(1.0)}}},  // last pass
                                  {"issues", issues.size()}};
    std::cout << out.dump(2) << std::endl;
  } else {
    std::printf("replayed %llu messages on %zu topics from %s; timing vs the recording: median %.3f ms late, p95 %.3f ms, max %.3f ms\n",
                static_cast<unsigned long long>(total), published.size(), flags.file.c_str(), pct(0.5), pct(0.95),
                pct(1.0));
  }
  return issues.empty() ? 0 : 1;
}

void register_replay_command(CLI::App& app) {
  auto flags = std::make_shared<ReplayFlags>();
  CLI::App* c = app.add_subcommand("replay", "republish an MCAP recording onto DDS with its original timing");
  add_dds_flags(*c, flags->dds);
  c->add_option("file", flags->file, "the MCAP file")->required()->check(CLI::ExistingFile);
  c->add_option("--rate", flags->rate, "playback speed (2 = twice as fast)")->check(CLI::Range(0.01, 100.0))->capture_default_str();
  c->add_option("--topics", flags->topics, "topics to replay: shell patterns on the ROS 2 or DDS name (default: all)");
  c->add_flag("--loop", flags->loop, "start again at the end, until Ctrl-C");
  c->add_option("--wait", flags->wait_s, "seconds to wait for subscribers before the first message")
      ->check(CLI::Range(0.0, 60.0))
      ->capture_default_str();
  c->add_flag("--json", flags->json, "machine-readable summary on stdout");
  c->final_callback([flags] { throw CLI::RuntimeError(run_replay(*flags)); });
}

}  // namespace mav::tools
