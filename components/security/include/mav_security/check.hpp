#pragma once
// Whether a host can start with a security directory: every check the DDS Security plugins make
// when a participant is created, done first so that a component refuses to start with one line
// that names the file and what is wrong, instead of Fast DDS's "cannot create participant".
#include <filesystem>
#include <optional>
#include <string>

namespace mav::security {

/// Nothing when `dir` holds valid credentials for `host`; otherwise why not, naming the file:
///   * every file of security_files(dir, host) present; key.pem not readable by group/others;
///   * the CA certificates and the host certificate within their validity (not expired, not
///     yet valid); the host certificate signed by the identity CA (strict X.509 checks, as the
///     PKI-DH plugin verifies it) and key.pem its private key;
///   * governance.p7s and the host's permissions.p7s: S/MIME signatures that verify against the
///     permissions CA ("governance.p7s: signature does not verify ..." when changed after
///     signing), the same text as the readable .xml copies, the grant for the certificate's
///     subject and within its validity.
std::optional<std::string> check_security_dir(const std::filesystem::path& dir, const std::string& host);

}  // namespace mav::security
