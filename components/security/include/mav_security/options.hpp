#pragma once
// What `mav security init` creates: the hosts to make identities for, the DDS domains the
// documents cover, how long everything is valid and how the RTPS messages are protected.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace mav::security {

struct SecurityInitOptions {
  /// Directory the credentials are written to (created if missing). Required.
  std::string out_dir;
  /// Hosts to create an identity and permissions for; each a row of host_access_table().
  std::vector<std::string> hosts = {"vehicle", "base_station", "sim", "observer"};
  /// DDS domain ids the governance and permissions apply to, [0, 230] (Fast DDS's port formula).
  int domain_min = 0;
  int domain_max = 230;
  /// Validity of the certificates and permission grants from now, days, [1, 3650]. They start
  /// one hour in the past so a host whose clock is a little behind still accepts them.
  int validity_days = 365;
  /// Key type of the CAs and host identities. Only "prime256v1" (EC P-256 with ECDSA-SHA256):
  /// the curve the builtin PKI-DH plugin signs with, and much cheaper than RSA on the vehicle.
  std::string key_type = "prime256v1";
  /// Whole-message protection in the governance: NONE|SIGN|ENCRYPT. NONE by default: the topic
  /// rules already protect every topic's data and metadata, and a per-message MAC on top costs
  /// latency on every datagram (measured with `mav bench dds --security`).
  std::string rtps_protection = "NONE";
  /// Per-message protection of the simulator's own streams (rt/clock, rt/*/sim/*): NONE|SIGN|
  /// ENCRYPT. NONE by default: they exist only on a test rig, stay access-controlled, and
  /// encrypting the 200 Hz clock and ground truth to every process is a cost no real vehicle has.
  std::string simulation_topics = "NONE";
  /// Submessage (metadata) protection of every flight stream, whose payload is always
  /// encrypted: ENCRYPT|SIGN. SIGN keeps heartbeats, acknowledgements and sequence numbers
  /// unforgeable without encrypting an already encrypted payload a second time per sample.
  std::string flight_metadata = "ENCRYPT";
  /// Replace files of an existing set (false: refuse, so a deployed fleet's keys are not lost).
  bool overwrite = false;
  /// Validity window override in seconds since the epoch (UTC), both or neither: for tests
  /// (credentials that expired, or are not valid yet). Unset: now - 1 h .. now + validity_days.
  std::optional<std::int64_t> not_before_unix_s;
  std::optional<std::int64_t> not_after_unix_s;

  /// Throws mav::config::ConfigError naming the field, the allowed values and the value.
  void validate() const;
};

/// The allowed key types and RTPS protection kinds, for help texts.
const std::vector<std::string>& allowed_key_types();
const std::vector<std::string>& allowed_rtps_protections();

}  // namespace mav::security
