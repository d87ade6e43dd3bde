// `mav bag info FILE.mcap`, and the registration of record / replay (bag_command.hpp).
#include "bag_command.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <iostream>

#include "mav_mcap/reader.hpp"
#include "record_command.hpp"
#include "replay_command.hpp"

namespace mav::tools {

namespace {

struct InfoFlags {
  std::string file;
  bool json = false;
};

/// Exit status 0 for an intact file, 1 when it is damaged (what is readable is still described,
/// each problem with its byte offset).
int run_info(const InfoFlags& flags) {
  mcap::Reader reader;
  reader.open(flags.file);
  const mcap::FileInfo info = reader.info();
  if (flags.json) {
    nlohmann::ordered_json channels = nlohmann::ordered_json::array();
    for (const auto& c : info.channels) {
      channels.push_back({{"topic", c.topic},
                          {"type", c.schema_name},
                          {"schema_encoding", c.schema_encoding},
                          {"message_encoding", c.message_encoding},
                          {"count", c.message_count}});
    }
    nlohmann::ordered_json issues = nlohmann::ordered_json::array();
    for (const auto& e : info.issues) issues.push_back(e.what());
    std::cout << nlohmann::ordered_json{{"file", info.path},
                                        {"bytes", info.file_size_bytes},
                                        {"profile", info.profile},
                                        {"library", info.library},
                                        {"messages", info.message_count},
                                        {"start_ns", info.start_time_ns},
                                        {"end_ns", info.end_time_ns},
                                        {"duration_s", 1e-9 * static_cast<double>(info.duration_ns)},
                                        {"chunks", info.chunk_count},
                                        {"indexed", info.from_summary},
                                        {"topics", channels},
                                        {"issues", issues}}
                     .dump(2)
              << std::endl;
  } else {
    std::cout << mcap::format_info(info);
    for (const auto& e : info.issues) std::cerr << "bag info: " << e.what() << std::endl;
  }
  return info.issues.empty() ? 0 : 1;
}

}  // namespace

void register_bag_commands(CLI::App& app) {
  register_record_command(app);
  register_replay_command(app);
  CLI::App* bag = app.add_subcommand("bag", "inspect MCAP recordings (like ros2 bag)");
  bag->require_subcommand(1);
  auto flags = std::make_shared<InfoFlags>();
  CLI::App* info = bag->add_subcommand("info", "topics, types, counts, duration and chunks of an MCAP file");
  info->add_option("file", flags->file, "the MCAP file")->required()->check(CLI::ExistingFile);
  info->add_flag("--json", flags->json, "machine-readable output");
  info->final_callback([flags] { throw CLI::RuntimeError(run_info(*flags)); });
}

}  // namespace mav::tools
