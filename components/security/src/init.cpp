#include "mav_security/init.hpp"

#include <sys/stat.h>

#include <ctime>
#include <stdexcept>
#include <utility>

#include "mav_files/atomic_file.hpp"
#include "mav_security/access_table.hpp"
#include "mav_security/documents.hpp"
#include "mav_security/layout.hpp"
#include "openssl_util.hpp"

namespace mav::security {

namespace fs = std::filesystem;

namespace {

constexpr mode_t kPublicFile = 0644;
constexpr mode_t kSecretFile = 0600;
constexpr std::int64_t kClockSkewAllowance_s = 3600;

struct PendingFile {
  fs::path path;
  std::string content;
  mode_t mode;
};

void make_directory(const fs::path& dir, mode_t mode) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir.string() + ": cannot create the directory (" + ec.message() + ")");
  if (!fs::is_directory(dir)) throw std::runtime_error(dir.string() + ": exists and is not a directory");
  if (::chmod(dir.c_str(), mode) != 0) throw std::runtime_error(dir.string() + ": cannot set the directory's mode");
}

}  // namespace

SecurityInitResult init_security(const SecurityInitOptions& options) {
  options.validate();
  const fs::path dir = fs::absolute(options.out_dir).lexically_normal();

  SecurityInitResult result;
  const std::int64_t now = static_cast<std::int64_t>(std::time(nullptr));
  result.not_before_unix_s = options.not_before_unix_s.value_or(now - kClockSkewAllowance_s);
  result.not_after_unix_s =
      options.not_after_unix_s.value_or(now + static_cast<std::int64_t>(options.validity_days) * 86400);

  // Everything is made in memory first: a failure leaves no half-made set behind.
  auto ca_spec = [&](const std::string& cn) {
    return detail::CertificateSpec{cn, true, result.not_before_unix_s, result.not_after_unix_s};
  };
  const detail::KeyPtr identity_ca_key = detail::generate_ec_key(options.key_type);
  const detail::CertPtr identity_ca =
      detail::make_certificate(ca_spec("mav identity CA"), identity_ca_key.get(), nullptr, identity_ca_key.get());
  const detail::KeyPtr permissions_ca_key = detail::generate_ec_key(options.key_type);
  const detail::CertPtr permissions_ca = detail::make_certificate(ca_spec("mav permissions CA"),
                                                                  permissions_ca_key.get(), nullptr,
                                                                  permissions_ca_key.get());

  DocumentScope scope{options.domain_min, options.domain_max, result.not_before_unix_s, result.not_after_unix_s};
  const std::string governance = governance_xml(scope, parse_protection(options.rtps_protection), parse_protection(options.simulation_topics),
                     parse_protection(options.flight_metadata));

  const HostSecurityFiles shared = security_files(dir, "");
  std::vector<PendingFile> files;
  for (const auto& host : options.hosts) {
    const HostSecurityFiles f = security_files(dir, host);
    const detail::KeyPtr key = detail::generate_ec_key(options.key_type);
    const detail::CertificateSpec spec{"mav " + host, false, result.not_before_unix_s, result.not_after_unix_s};
    const detail::CertPtr cert = detail::make_certificate(spec, key.get(), identity_ca.get(), identity_ca_key.get());
    const std::string permissions =
        permissions_xml(*find_host_access(host), detail::subject_rfc2253(cert.get()), scope);
    files.push_back({f.certificate, detail::certificate_pem(cert.get()), kPublicFile});
    files.push_back({f.private_key, detail::private_key_pem(key.get()), kSecretFile});
    files.push_back({f.permissions_xml, permissions, kPublicFile});
    files.push_back({f.permissions,
                     detail::smime_sign_text(permissions, permissions_ca.get(), permissions_ca_key.get()),
                     kPublicFile});
  }
  files.push_back({shared.identity_ca, detail::certificate_pem(identity_ca.get()), kPublicFile});
  files.push_back({shared.permissions_ca, detail::certificate_pem(permissions_ca.get()), kPublicFile});
  files.push_back({shared.governance_xml, governance, kPublicFile});
  files.push_back({shared.governance,
                   detail::smime_sign_text(governance, permissions_ca.get(), permissions_ca_key.get()), kPublicFile});

  if (!options.overwrite) {
    for (const auto& f : files) {
      std::error_code ec;
      if (fs::exists(f.path, ec)) {
        throw std::runtime_error(f.path.string() +
                                 ": already exists; init never replaces credentials unless asked to (--force), "
                                 "so a deployed fleet keeps its keys");
      }
    }
  }
  make_directory(dir, 0755);
  // Host folders 0700: they hold the host's private key.
  for (const auto& host : options.hosts) make_directory(dir / host, 0700);
  for (const auto& f : files) {
    // Exact mode (0600 until then: a private key is never readable by others, not even briefly)
    // and fsync: credentials must survive a power cut of the ground station too.
    files::write_file_atomically(f.path, f.content, {.mode = f.mode, .sync = true});
    result.files.push_back(f.path);
  }
  return result;
}

}  // namespace mav::security
