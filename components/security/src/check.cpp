#include "mav_security/check.hpp"
#include "mav_security/documents.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cstdio>
#include <ctime>

#include "text_file.hpp"
#include "mav_security/access_table.hpp"
#include "mav_security/layout.hpp"
#include "openssl_util.hpp"

namespace mav::security {

namespace fs = std::filesystem;

namespace {

std::string utc(std::int64_t unix_s) { return format_utc(unix_s, "%Y-%m-%d %H:%M:%S UTC"); }

std::string without_cr(std::string s) {
  s.erase(std::remove(s.begin(), s.end(), '\r'), s.end());
  return s;
}

/// The text of the first <tag>...</tag> in `xml`; empty when absent.
std::string element_text(const std::string& xml, const std::string& tag) {
  const std::string open = "<" + tag + ">", close = "</" + tag + ">";
  const auto a = xml.find(open);
  if (a == std::string::npos) return "";
  const auto b = xml.find(close, a + open.size());
  if (b == std::string::npos) return "";
  return xml.substr(a + open.size(), b - a - open.size());
}

/// "2025-01-31T12:00:00" (UTC) -> seconds since the epoch; false when malformed.
bool parse_xml_time(const std::string& text, std::int64_t& unix_s) {
  std::tm tm{};
  char tail = 0;
  if (std::sscanf(text.c_str(), "%4d-%2d-%2dT%2d:%2d:%2d%c", &tm.tm_year, &tm.tm_mon, &tm.tm_mday, &tm.tm_hour,
                  &tm.tm_min, &tm.tm_sec, &tail) != 6) {
    return false;
  }
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  unix_s = static_cast<std::int64_t>(timegm(&tm));
  return true;
}

/// A certificate's validity against the current time.
std::optional<std::string> check_validity(const fs::path& file, X509* cert, std::int64_t now) {
  const std::int64_t from = detail::not_before_unix_s(cert), until = detail::not_after_unix_s(cert);
  if (now < from) {
    return file.string() + ": certificate not valid yet (valid from " + utc(from) + ", now " + utc(now) +
           "): is this host's clock right?";
  }
  if (now > until) {
    return file.string() + ": certificate expired on " + utc(until) + " (now " + utc(now) +
           "): make a new set with `mav security init`";
  }
  return std::nullopt;
}

/// Loads a PEM certificate and checks its validity.
std::optional<std::string> load_certificate(const fs::path& file, std::int64_t now, detail::CertPtr& out) {
  std::string error;
  out = detail::read_certificate(file, error);
  if (!out) return file.string() + ": " + error;
  return check_validity(file, out.get(), now);
}

/// Verifies an S/MIME document against the permissions CA and compares it to its .xml copy.
std::optional<std::string> load_signed(const fs::path& p7s, const fs::path& xml, const fs::path& ca_file, X509* ca,
                                       std::string& text) {
  std::string smime, error;
  if (!detail::read_text_file(p7s, smime, error)) return p7s.string() + ": " + error;
  const detail::VerifiedText v = detail::smime_verify_text(smime, ca);
  if (!v.text) {
    return p7s.string() + ": signature does not verify against " + ca_file.string() + " (" + v.error +
           "): the document was changed after signing, or another permissions CA signed it";
  }
  text = without_cr(*v.text);
  std::string copy;
  if (!detail::read_text_file(xml, copy, error)) return xml.string() + ": " + error;
  if (without_cr(copy) != text) {
    return xml.string() + ": differs from the document signed in " + p7s.filename().string() +
           " (the plugins enforce the signed one; edit the table and re-run `mav security init` instead)";
  }
  return std::nullopt;
}

}  // namespace

std::optional<std::string> check_security_dir(const fs::path& dir, const std::string& host) {
  if (!is_valid_host_name(host)) {
    return "security: the host must be a folder name of [a-z0-9_] (one of " + known_host_names() + "), got '" +
           host + "'";
  }
  if (find_host_access(host) == nullptr) {
    return "security: unknown host '" + host + "' (the access table has " + known_host_names() + ")";
  }
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return dir.string() + ": not a directory (make one with `mav security init --out DIR`)";
  const HostSecurityFiles f = security_files(dir, host);
  for (const fs::path& p : {f.identity_ca, f.permissions_ca, f.governance_xml, f.governance, f.certificate,
                            f.private_key, f.permissions_xml, f.permissions}) {
    if (!fs::is_regular_file(p, ec)) {
      return p.string() + ": missing (`mav security init --out " + dir.string() + " --hosts " + host +
             "` makes a complete set)";
    }
  }
  struct stat key_stat {};
  if (::stat(f.private_key.c_str(), &key_stat) != 0) return f.private_key.string() + ": cannot stat it";
  if ((key_stat.st_mode & 077) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(key_stat.st_mode & 07777));
    return f.private_key.string() + ": mode " + mode +
           " lets other users read the private key; expected 0600 (chmod 600 " + f.private_key.string() + ")";
  }

  const std::int64_t now = static_cast<std::int64_t>(std::time(nullptr));
  detail::CertPtr identity_ca, permissions_ca, cert;
  if (auto e = load_certificate(f.identity_ca, now, identity_ca)) return e;
  if (auto e = load_certificate(f.permissions_ca, now, permissions_ca)) return e;
  if (auto e = load_certificate(f.certificate, now, cert)) return e;
  if (auto e = detail::verify_chain(cert.get(), identity_ca.get())) {
    return f.certificate.string() + ": not a valid identity issued by " + f.identity_ca.string() + " (" + *e + ")";
  }
  std::string error;
  const detail::KeyPtr key = detail::read_private_key(f.private_key, error);
  if (!key) return f.private_key.string() + ": " + error;
  if (X509_check_private_key(cert.get(), key.get()) != 1) {
    detail::take_openssl_errors();
    return f.private_key.string() + ": not the private key of " + f.certificate.string();
  }

  std::string governance, permissions;
  if (auto e = load_signed(f.governance, f.governance_xml, f.permissions_ca, permissions_ca.get(), governance)) return e;
  if (auto e = load_signed(f.permissions, f.permissions_xml, f.permissions_ca, permissions_ca.get(), permissions)) {
    return e;
  }
  const std::string subject = detail::subject_rfc2253(cert.get());
  const std::string granted = element_text(permissions, "subject_name");
  if (granted != subject) {
    return f.permissions.string() + ": the grant is for '" + granted + "', but " + f.certificate.string() +
           " is '" + subject + "'";
  }
  std::int64_t from = 0, until = 0;
  if (!parse_xml_time(element_text(permissions, "not_before"), from) ||
      !parse_xml_time(element_text(permissions, "not_after"), until)) {
    return f.permissions.string() + ": the grant has no readable <validity> (not_before, not_after)";
  }
  if (now < from) return f.permissions.string() + ": the grant is not valid yet (from " + utc(from) + ")";
  if (now > until) return f.permissions.string() + ": the grant expired on " + utc(until);
  return std::nullopt;
}

}  // namespace mav::security
