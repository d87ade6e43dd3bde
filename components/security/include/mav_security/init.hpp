#pragma once
// `mav security init`: a complete DDS Security directory for a deployment, made in one go.
//
// Two self-signed CAs (EC P-256, ECDSA-SHA256): the identity CA signs every host's certificate
// (authentication, builtin.PKI-DH), the permissions CA signs the governance and each host's
// permissions (access control, builtin.Access-Permissions). The CA private keys are used in
// memory and never written: to add a host or change a rule, make a new set and roll it out
// whole. No secret but the host's own key.pem ever needs to be on a host.
#include <filesystem>
#include <string>
#include <vector>

#include "mav_security/options.hpp"

namespace mav::security {

struct SecurityInitResult {
  std::vector<std::filesystem::path> files;  // every file written, in writing order
  std::int64_t not_before_unix_s = 0;        // validity of the certificates and grants
  std::int64_t not_after_unix_s = 0;
};

/// Writes the layout of layout.hpp under options.out_dir (created if missing; host folders
/// 0700, key.pem 0600, the rest 0644), each file to a temporary name first and renamed.
/// Throws mav::config::ConfigError for invalid options and std::runtime_error naming the file
/// for an existing set (unless options.overwrite) or an I/O or OpenSSL failure.
SecurityInitResult init_security(const SecurityInitOptions& options);

}  // namespace mav::security
