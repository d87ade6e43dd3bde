#include "tool_participant.hpp"

#include <CLI/CLI.hpp>

#include <cstdlib>

#include "mav_runtime/transport.hpp"

namespace mav::tools {

void add_dds_flags(CLI::App& command, DdsFlags& flags) {
  if (const char* d = std::getenv("MAV_DOMAIN"); d != nullptr) flags.domain_id = std::atoi(d);
  command.add_option("--domain", flags.domain_id, "DDS domain id (env MAV_DOMAIN)")->check(CLI::Range(0, 230))
      ->capture_default_str();
  command.add_option("--transport", flags.transport, "shm|udp|tcp|lossy-udp on 127.0.0.1, or the XML profile's")
      ->check(CLI::IsMember(runtime::transport_names()))->capture_default_str();
  command.add_option("--qos", flags.qos_file, "Fast DDS XML profiles (default config/qos/profiles.xml)");
  command.add_option("--participant-profile", flags.participant_profile, "participant profile")->capture_default_str();
  command.add_option("--security", flags.security_dir,
                     "DDS Security directory (mav security init): join a secured system as its listen-only 'observer'");
}

ToolParticipant::ToolParticipant(const DdsFlags& flags, const std::string& what) {
  runtime::ParticipantOptions o;
  o.domain_id = flags.domain_id;
  o.transport = runtime::parse_transport(flags.transport);
  o.qos_file = flags.qos_file;
  o.participant_profile = flags.participant_profile;
  o.name = "mav " + what;
  if (!flags.security_dir.empty()) {
    o.security_dir = flags.security_dir;
    o.host = "observer";
  }
  participant = std::make_unique<runtime::Participant>(o, log, counters);
}

}  // namespace mav::tools
