#pragma once
// Where the files of a security directory live (what init_security writes, check_security_dir
// reads and the runtime hands to the DDS Security plugins):
//   DIR/identity_ca.pem  DIR/permissions_ca.pem  DIR/governance.xml  DIR/governance.p7s
//   DIR/<host>/cert.pem  DIR/<host>/key.pem (0600)  DIR/<host>/permissions.xml  .../permissions.p7s
// Shared files are public; a host needs only its own folder besides them (copy the rest, never
// another host's key.pem). The .xml files are the readable copies; the plugins read the .p7s.
#include <filesystem>
#include <string>

namespace mav::security {

struct HostSecurityFiles {
  std::filesystem::path identity_ca;     // certificate of the CA that signs every host identity
  std::filesystem::path permissions_ca;  // certificate of the CA that signs governance + permissions
  std::filesystem::path governance_xml;
  std::filesystem::path governance;      // governance.p7s (S/MIME signed)
  std::filesystem::path certificate;     // <host>/cert.pem
  std::filesystem::path private_key;     // <host>/key.pem
  std::filesystem::path permissions_xml;
  std::filesystem::path permissions;     // <host>/permissions.p7s (S/MIME signed)
};

/// The files of `host` under `dir` (no check that they exist).
HostSecurityFiles security_files(const std::filesystem::path& dir, const std::string& host);

/// Whether `host` may name a credentials folder: [a-z0-9_]+, so it cannot climb out of `dir`.
bool is_valid_host_name(const std::string& host);

}  // namespace mav::security
