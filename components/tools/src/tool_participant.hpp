#pragma once
// The DDS flags every `mav` subcommand that joins the system shares, and its participant.
#include <memory>
#include <string>

#include "mav_runtime/participant.hpp"

namespace CLI {
class App;
}

namespace mav::tools {

struct DdsFlags {
  int domain_id = 0;               // env MAV_DOMAIN overrides the default
  std::string transport = "shm";
  std::string qos_file;
  std::string participant_profile = "wired";
  /// DDS Security directory (`mav security init`): the tool authenticates as its "observer"
  /// identity, which may subscribe every topic and publish none. "" = security off.
  std::string security_dir;
};

/// Adds --domain, --transport, --qos, --participant-profile and --security to a subcommand.
void add_dds_flags(CLI::App& command, DdsFlags& flags);

/// A participant for a command-line tool, named "mav <what>" in discovery.
struct ToolParticipant {
  ToolParticipant(const DdsFlags& flags, const std::string& what);
  runtime::Logger log{runtime::LogLevel::kWarn};
  runtime::Counters counters;
  std::unique_ptr<runtime::Participant> participant;
};

}  // namespace mav::tools
