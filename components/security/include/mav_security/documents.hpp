#pragma once
// The OMG DDS Security governance and permissions documents (DDS-Security 1.1, Sec. 9.4.1.2 and
// 9.4.1.3), generated from the access table. Elements are written in the order of the schema:
// the builtin Fast DDS parser reads them in sequence and refuses any other order.
#include <cstdint>
#include <string>

#include "mav_security/access_table.hpp"

namespace mav::security {

struct DocumentScope {
  int domain_min = 0;
  int domain_max = 230;
  std::int64_t not_before_unix_s = 0;  // grant validity (UTC)
  std::int64_t not_after_unix_s = 0;
};

/// Domain rule: unauthenticated participants refused, join access control on, discovery and
/// liveliness encrypted, `rtps_protection` on whole messages, then
/// topic_protection_rules(simulation_topics, flight_metadata).
std::string governance_xml(const DocumentScope& scope, Protection rtps_protection,
                           Protection simulation_topics = Protection::kNone,
                           Protection flight_metadata = Protection::kEncrypt);

/// One grant for `subject_name` (the host certificate's subject, RFC 2253: "CN=mav vehicle,O=mav"):
/// an allow rule with the host's publish and subscribe patterns, default DENY.
std::string permissions_xml(const HostAccess& host, const std::string& subject_name, const DocumentScope& scope);

/// "2025-01-31T12:00:00": UTC time as the permissions schema writes it.
std::string format_xml_time(std::int64_t unix_s);
/// A Unix time as UTC text with a strftime `format` ("%Y-%m-%d %H:%M UTC" for messages).
std::string format_utc(std::int64_t unix_s, const char* format);

/// The subject of a host's identity certificate.
std::string host_subject_name(const std::string& host);

}  // namespace mav::security
