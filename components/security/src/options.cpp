#include "mav_security/options.hpp"

#include <algorithm>
#include <set>

#include "mav_config/config.hpp"
#include "mav_security/access_table.hpp"

namespace mav::security {

namespace {

constexpr const char* kOwner = "security::SecurityInitOptions";

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : "|") + s;
  return out;
}

bool contains(const std::vector<std::string>& items, const std::string& s) {
  return std::find(items.begin(), items.end(), s) != items.end();
}

}  // namespace

const std::vector<std::string>& allowed_key_types() {
  static const std::vector<std::string> types = {"prime256v1"};
  return types;
}

const std::vector<std::string>& allowed_rtps_protections() {
  static const std::vector<std::string> kinds = {"NONE", "SIGN", "ENCRYPT"};
  return kinds;
}

void SecurityInitOptions::validate() const {
  using config::ConfigError;
  if (out_dir.empty()) throw ConfigError(kOwner, "out_dir", "a directory to write the credentials to", "nothing");
  if (hosts.empty()) throw ConfigError(kOwner, "hosts", "at least one of " + known_host_names(), "none");
  std::set<std::string> seen;
  for (const auto& h : hosts) {
    if (find_host_access(h) == nullptr) throw ConfigError(kOwner, "hosts", "hosts among " + known_host_names(), "'" + h + "'");
    if (!seen.insert(h).second) throw ConfigError(kOwner, "hosts", "each host once", "'" + h + "' twice");
  }
  config::check_in_range(kOwner, "domain_min", domain_min, {0, 230});
  config::check_in_range(kOwner, "domain_max", domain_max, {0, 230});
  if (domain_max < domain_min) {
    throw ConfigError(kOwner, "domain_max", "a domain id >= domain_min (" + std::to_string(domain_min) + ")",
                      std::to_string(domain_max));
  }
  config::check_in_range(kOwner, "validity_days", validity_days, {1, 3650});
  if (!contains(allowed_key_types(), key_type)) {
    throw ConfigError(kOwner, "key_type", join(allowed_key_types()) + " (EC P-256, what the PKI-DH plugin signs with)",
                      "'" + key_type + "'");
  }
  if (!contains(allowed_rtps_protections(), rtps_protection)) {
    throw ConfigError(kOwner, "rtps_protection", join(allowed_rtps_protections()), "'" + rtps_protection + "'");
  }
  if (flight_metadata != "ENCRYPT" && flight_metadata != "SIGN") {
    throw ConfigError(kOwner, "flight_metadata", "ENCRYPT|SIGN", "'" + flight_metadata + "'");
  }
  if (!contains(allowed_rtps_protections(), simulation_topics)) {
    throw ConfigError(kOwner, "simulation_topics", join(allowed_rtps_protections()), "'" + simulation_topics + "'");
  }
  if (not_before_unix_s.has_value() != not_after_unix_s.has_value()) {
    throw ConfigError(kOwner, not_before_unix_s ? "not_after_unix_s" : "not_before_unix_s",
                      "both validity overrides or neither", "only one of them");
  }
  if (not_before_unix_s && *not_after_unix_s <= *not_before_unix_s) {
    throw ConfigError(kOwner, "not_after_unix_s",
                      "a time after not_before_unix_s (" + std::to_string(*not_before_unix_s) + ")",
                      std::to_string(*not_after_unix_s));
  }
}

}  // namespace mav::security
