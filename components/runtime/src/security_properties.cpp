#include "security_properties.hpp"

#include <filesystem>
#include <stdexcept>

#include "mav_security/check.hpp"
#include "mav_security/layout.hpp"

namespace mav::runtime {

void require_valid_security(const std::string& dir, const std::string& host) {
  if (const auto problem = security::check_security_dir(dir, host)) {
    throw std::runtime_error("security: " + *problem);
  }
}

void add_security_properties(const std::string& dir, const std::string& host,
                             eprosima::fastdds::dds::DomainParticipantQos& pqos) {  // Absolute paths: the plugins open the files relative to the working directory otherwise.
  const auto f = security::security_files(std::filesystem::absolute(dir).lexically_normal(), host);
  auto uri = [](const std::filesystem::path& p) { return "file://" + p.string(); };
  auto& props = pqos.properties().properties();
  props.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", uri(f.identity_ca));
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(f.certificate));
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", uri(f.private_key));
  props.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", uri(f.permissions_ca));
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", uri(f.governance));
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", uri(f.permissions));
  props.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace mav::runtime
