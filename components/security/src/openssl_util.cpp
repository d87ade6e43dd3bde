#include "openssl_util.hpp"

#include <openssl/bio.h>
#include <openssl/bn.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/x509v3.h>

#include <ctime>
#include <stdexcept>

namespace mav::security::detail {

namespace {

struct BioFree {
  void operator()(BIO* b) const { BIO_free_all(b); }
};
struct Pkcs7Free {
  void operator()(PKCS7* p) const { PKCS7_free(p); }
};
struct StoreFree {
  void operator()(X509_STORE* s) const { X509_STORE_free(s); }
};
struct StoreCtxFree {
  void operator()(X509_STORE_CTX* c) const { X509_STORE_CTX_free(c); }
};
struct BnFree {
  void operator()(BIGNUM* b) const { BN_free(b); }
};
using BioPtr = std::unique_ptr<BIO, BioFree>;
using Pkcs7Ptr = std::unique_ptr<PKCS7, Pkcs7Free>;
using StorePtr = std::unique_ptr<X509_STORE, StoreFree>;
using StoreCtxPtr = std::unique_ptr<X509_STORE_CTX, StoreCtxFree>;
using BnPtr = std::unique_ptr<BIGNUM, BnFree>;

[[noreturn]] void fail(const std::string& what) {
  const std::string why = take_openssl_errors();
  throw std::runtime_error(what + (why.empty() ? "" : " (" + why + ")"));
}

BioPtr memory_bio() {
  BioPtr b(BIO_new(BIO_s_mem()));
  if (!b) fail("cannot allocate an OpenSSL memory buffer");
  return b;
}

BioPtr read_only_bio(const std::string& data) {
  BioPtr b(BIO_new_mem_buf(data.data(), static_cast<int>(data.size())));
  if (!b) fail("cannot allocate an OpenSSL memory buffer");
  return b;
}

std::string bio_text(BIO* b) {
  char* data = nullptr;
  const long n = BIO_get_mem_data(b, &data);
  return n > 0 ? std::string(data, static_cast<std::size_t>(n)) : std::string();
}

void add_extension(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  X509_EXTENSION* ext = X509V3_EXT_conf_nid(nullptr, &ctx, nid, value);
  if (ext == nullptr) fail(std::string("cannot make the certificate extension ") + OBJ_nid2sn(nid) + "=" + value);
  const int ok = X509_add_ext(cert, ext, -1);
  X509_EXTENSION_free(ext);
  if (ok != 1) fail(std::string("cannot add the certificate extension ") + OBJ_nid2sn(nid));
}

std::int64_t asn1_unix_s(const ASN1_TIME* t) {
  std::tm tm{};
  if (t == nullptr || ASN1_TIME_to_tm(t, &tm) != 1) return 0;
  return static_cast<std::int64_t>(timegm(&tm));
}

}  // namespace

std::string take_openssl_errors() {
  std::string out;
  while (const unsigned long e = ERR_get_error()) {
    char buf[256];
    ERR_error_string_n(e, buf, sizeof buf);
    // "error:1C800064:Provider routines::bad decrypt" -> keep the readable tail.
    std::string text(buf);
    const auto colon = text.find("::");
    if (colon != std::string::npos) {
      const auto start = text.rfind(':', colon - 1);
      if (start != std::string::npos) text = text.substr(start + 1);
    }
    out += (out.empty() ? "" : "; ") + text;
  }
  return out;
}

KeyPtr generate_ec_key(const std::string& curve) {
  KeyPtr key(EVP_EC_gen(curve.c_str()));
  if (!key) fail("cannot generate an EC key on " + curve);
  return key;
}

CertPtr make_certificate(const CertificateSpec& spec, EVP_PKEY* subject_key, X509* issuer, EVP_PKEY* issuer_key) {
  CertPtr cert(X509_new());
  if (!cert) fail("cannot allocate a certificate");
  X509* x = cert.get();
  if (X509_set_version(x, 2) != 1) fail("cannot set the certificate version");  // 2 = X.509 v3

  // A random positive serial (RFC 5280: unique per CA, at most 20 octets).
  BnPtr serial(BN_new());
  if (!serial || BN_rand(serial.get(), 127, BN_RAND_TOP_ONE, BN_RAND_BOTTOM_ANY) != 1 ||
      BN_to_ASN1_INTEGER(serial.get(), X509_get_serialNumber(x)) == nullptr) {
    fail("cannot set the certificate serial number");
  }
  if (ASN1_TIME_set(X509_getm_notBefore(x), static_cast<time_t>(spec.not_before_unix_s)) == nullptr ||
      ASN1_TIME_set(X509_getm_notAfter(x), static_cast<time_t>(spec.not_after_unix_s)) == nullptr) {
    fail("cannot set the certificate validity");
  }
  // O first, CN second: RFC 2253 prints the most specific part first, "CN=...,O=mav".
  X509_NAME* name = X509_get_subject_name(x);
  const auto* org = reinterpret_cast<const unsigned char*>("mav");
  const auto* cn = reinterpret_cast<const unsigned char*>(spec.common_name.c_str());
  if (X509_NAME_add_entry_by_txt(name, "O", MBSTRING_UTF8, org, -1, -1, 0) != 1 ||
      X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_UTF8, cn, -1, -1, 0) != 1) {
    fail("cannot set the certificate subject CN=" + spec.common_name);
  }
  X509* signer = issuer != nullptr ? issuer : x;
  if (X509_set_issuer_name(x, X509_get_subject_name(signer)) != 1) fail("cannot set the certificate issuer");
  if (X509_set_pubkey(x, subject_key) != 1) fail("cannot set the certificate key");

  if (spec.is_ca) {
    add_extension(x, signer, NID_basic_constraints, "critical,CA:TRUE");
    // digitalSignature as well: the permissions CA signs the S/MIME documents itself, and
    // OpenSSL's S/MIME purpose check wants it on the signer.
    add_extension(x, signer, NID_key_usage, "critical,keyCertSign,cRLSign,digitalSignature");
  } else {
    add_extension(x, signer, NID_basic_constraints, "critical,CA:FALSE");
    add_extension(x, signer, NID_key_usage, "critical,digitalSignature,keyAgreement");
  }
  add_extension(x, signer, NID_subject_key_identifier, "hash");
  add_extension(x, signer, NID_authority_key_identifier, "keyid:always");

  if (X509_sign(x, issuer_key, EVP_sha256()) <= 0) fail("cannot sign the certificate CN=" + spec.common_name);
  return cert;
}

std::string certificate_pem(X509* cert) {
  BioPtr b = memory_bio();
  if (PEM_write_bio_X509(b.get(), cert) != 1) fail("cannot encode a certificate as PEM");
  return bio_text(b.get());
}

std::string private_key_pem(EVP_PKEY* key) {
  BioPtr b = memory_bio();
  if (PEM_write_bio_PrivateKey(b.get(), key, nullptr, nullptr, 0, nullptr, nullptr) != 1) {
    fail("cannot encode a private key as PEM");
  }
  return bio_text(b.get());
}

std::string smime_sign_text(const std::string& document, X509* signer, EVP_PKEY* key) {
  constexpr int kFlags = PKCS7_DETACHED | PKCS7_TEXT | PKCS7_STREAM;
  BioPtr in = read_only_bio(document);
  Pkcs7Ptr p7(PKCS7_sign(signer, key, nullptr, in.get(), kFlags));
  if (!p7) fail("cannot sign the document (PKCS#7)");
  BioPtr out = memory_bio();
  // With PKCS7_STREAM the content is read (and signed) while it is written out.
  if (SMIME_write_PKCS7(out.get(), p7.get(), in.get(), kFlags) != 1) fail("cannot write the S/MIME document");
  return bio_text(out.get());
}

VerifiedText smime_verify_text(const std::string& smime, X509* ca) {
  ERR_clear_error();
  BioPtr in = read_only_bio(smime);
  BIO* content = nullptr;
  Pkcs7Ptr p7(SMIME_read_PKCS7(in.get(), &content));
  BioPtr content_owner(content);
  if (!p7) return {std::nullopt, "not an S/MIME signed document (" + take_openssl_errors() + ")"};
  StorePtr store(X509_STORE_new());
  if (!store || X509_STORE_add_cert(store.get(), ca) != 1) return {std::nullopt, "cannot build the trust store"};
  BioPtr out = memory_bio();
  // As the builtin access-control plugin calls it: the signer's certificate from the document,
  // verified up to the permissions CA; PKCS7_TEXT strips the text/plain MIME header.
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content, out.get(), PKCS7_TEXT) != 1) {
    return {std::nullopt, take_openssl_errors()};
  }
  return {bio_text(out.get()), ""};
}

CertPtr read_certificate(const std::filesystem::path& file, std::string& error) {
  ERR_clear_error();
  BioPtr in(BIO_new_file(file.c_str(), "r"));
  if (!in) {
    error = "cannot open it";
    return nullptr;
  }
  CertPtr cert(PEM_read_bio_X509(in.get(), nullptr, nullptr, nullptr));
  if (!cert) error = "not a PEM certificate (" + take_openssl_errors() + ")";
  return cert;
}

KeyPtr read_private_key(const std::filesystem::path& file, std::string& error) {
  ERR_clear_error();
  BioPtr in(BIO_new_file(file.c_str(), "r"));
  if (!in) {
    error = "cannot open it";
    return nullptr;
  }
  KeyPtr key(PEM_read_bio_PrivateKey(in.get(), nullptr, nullptr, nullptr));
  if (!key) error = "not an unencrypted PEM private key (" + take_openssl_errors() + ")";
  return key;
}

std::string subject_rfc2253(X509* cert) {
  BioPtr b = memory_bio();
  X509_NAME_print_ex(b.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253 & ~ASN1_STRFLGS_ESC_MSB);
  return bio_text(b.get());
}

std::int64_t not_before_unix_s(X509* cert) { return asn1_unix_s(X509_get0_notBefore(cert)); }
std::int64_t not_after_unix_s(X509* cert) { return asn1_unix_s(X509_get0_notAfter(cert)); }

std::optional<std::string> verify_chain(X509* cert, X509* ca) {
  ERR_clear_error();
  StorePtr store(X509_STORE_new());
  StoreCtxPtr ctx(X509_STORE_CTX_new());
  if (!store || !ctx || X509_STORE_add_cert(store.get(), ca) != 1 ||
      X509_STORE_CTX_init(ctx.get(), store.get(), cert, nullptr) != 1) {
    return "cannot build the trust store (" + take_openssl_errors() + ")";
  }
  X509_STORE_CTX_set_flags(ctx.get(), X509_V_FLAG_X509_STRICT | X509_V_FLAG_CHECK_SS_SIGNATURE | X509_V_FLAG_POLICY_CHECK);
  if (X509_verify_cert(ctx.get()) == 1) return std::nullopt;
  return std::string(X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())));
}

}  // namespace mav::security::detail
