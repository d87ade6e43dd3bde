#include "mav_security/layout.hpp"

#include <algorithm>

namespace mav::security {

HostSecurityFiles security_files(const std::filesystem::path& dir, const std::string& host) {
  HostSecurityFiles f;
  f.identity_ca = dir / "identity_ca.pem";
  f.permissions_ca = dir / "permissions_ca.pem";
  f.governance_xml = dir / "governance.xml";
  f.governance = dir / "governance.p7s";
  f.certificate = dir / host / "cert.pem";
  f.private_key = dir / host / "key.pem";
  f.permissions_xml = dir / host / "permissions.xml";
  f.permissions = dir / host / "permissions.p7s";
  return f;
}

bool is_valid_host_name(const std::string& host) {
  return !host.empty() && std::all_of(host.begin(), host.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
}

}  // namespace mav::security
