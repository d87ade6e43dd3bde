#pragma once
// The few OpenSSL (libcrypto 3) operations the security directory needs, with owning pointers
// and errors as text: EC keys, X.509 certificates, S/MIME (PKCS#7 detached, text) signatures.
#include <openssl/evp.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

namespace mav::security::detail {

struct KeyFree {
  void operator()(EVP_PKEY* k) const { EVP_PKEY_free(k); }
};
struct CertFree {
  void operator()(X509* c) const { X509_free(c); }
};
using KeyPtr = std::unique_ptr<EVP_PKEY, KeyFree>;
using CertPtr = std::unique_ptr<X509, CertFree>;

/// Everything on OpenSSL's error queue of this thread, "; "-joined (and the queue cleared).
std::string take_openssl_errors();

/// A fresh EC key on the named curve; throws std::runtime_error.
KeyPtr generate_ec_key(const std::string& curve);

struct CertificateSpec {
  std::string common_name;  // CN; O is always "mav"
  bool is_ca = false;       // CA: may sign certificates (and, for the permissions CA, documents)
  std::int64_t not_before_unix_s = 0;
  std::int64_t not_after_unix_s = 0;
};

/// An X.509 v3 certificate for `subject_key`, signed (ECDSA-SHA256) by `issuer_key`; self-signed
/// when `issuer` is null. Extensions satisfy OpenSSL's strict chain checks, which the PKI-DH
/// plugin applies: critical basicConstraints and keyUsage, subject and authority key ids.
CertPtr make_certificate(const CertificateSpec& spec, EVP_PKEY* subject_key, X509* issuer, EVP_PKEY* issuer_key);

std::string certificate_pem(X509* cert);
/// Unencrypted PKCS#8 ("BEGIN PRIVATE KEY"), what the plugin reads without a password.
std::string private_key_pem(EVP_PKEY* key);

/// `document` signed as `openssl smime -sign -text` writes it: multipart/signed, the text/plain
/// content in clear and a detached PKCS#7 signature by `signer` (certificate included).
std::string smime_sign_text(const std::string& document, X509* signer, EVP_PKEY* key);

/// The signed text of an S/MIME document, when its signature verifies against `ca` (the
/// permissions CA) as the access-control plugin verifies it; otherwise the reason.
struct VerifiedText {
  std::optional<std::string> text;
  std::string error;
};
VerifiedText smime_verify_text(const std::string& smime, X509* ca);

/// nullptr and the reason in `error` when the file is not a PEM certificate / private key.
CertPtr read_certificate(const std::filesystem::path& file, std::string& error);
KeyPtr read_private_key(const std::filesystem::path& file, std::string& error);

/// "CN=mav vehicle,O=mav": the subject in RFC 2253 form, as the plugin compares it to grants.
std::string subject_rfc2253(X509* cert);

/// Seconds since the epoch of the certificate's notBefore / notAfter.
std::int64_t not_before_unix_s(X509* cert);
std::int64_t not_after_unix_s(X509* cert);

/// Verifies `cert` against the trust anchor `ca` with the flags the PKI-DH plugin uses (strict
/// X.509, self-signature and policy checks); the reason when it does not verify.
std::optional<std::string> verify_chain(X509* cert, X509* ca);

}  // namespace mav::security::detail
