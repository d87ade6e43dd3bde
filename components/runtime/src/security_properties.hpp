#pragma once
// DDS Security for a participant: the properties that switch on Fast DDS's builtin plugins
// (authentication builtin.PKI-DH, access control builtin.Access-Permissions, cryptography
// builtin.AES-GCM-GMAC) with the credentials of one host of a security directory
// (mav_security/layout.hpp).
#include <string>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

namespace mav::runtime {

/// Throws std::runtime_error with mav::security::check_security_dir's message ("security: <file>:
/// <what is wrong>") when `host` cannot start with the credentials in `dir`.
void require_valid_security(const std::string& dir, const std::string& host);

/// Adds the plugins' properties (file:// URIs of absolute paths) for `host` to `pqos`.
void add_security_properties(const std::string& dir, const std::string& host,
                             eprosima::fastdds::dds::DomainParticipantQos& pqos);

}  // namespace mav::runtime
