// init_security writes a complete set that check_security_dir accepts; every kind of damage a
// host could meet (tampered documents, expired or foreign certificates, a readable key) is refused
// with the file named.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "mav_security/check.hpp"
#include "mav_security/init.hpp"
#include "mav_security/layout.hpp"

using namespace mav::security;
namespace fs = std::filesystem;

namespace {

class SecurityDir : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(::testing::TempDir()) / ("mav_security_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  SecurityInitOptions options(const fs::path& dir) const {
    SecurityInitOptions o;
    o.out_dir = dir.string();
    return o;
  }
  std::string check(const std::string& host) const { return check_security_dir(dir_, host).value_or(""); }

  static std::string read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  static void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }
  /// Replaces the first `from` in the file by `to` (same length: a flipped byte).
  static void tamper(const fs::path& p, const std::string& from, const std::string& to) {
    std::string text = read(p);
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from << " not in " << p;
    text.replace(at, from.size(), to);
    write(p, text);
  }
  static unsigned mode_of(const fs::path& p) {
    struct stat st {};
    ::stat(p.c_str(), &st);
    return st.st_mode & 07777;
  }

  fs::path dir_;
};

}  // namespace

TEST_F(SecurityDir, InitWritesEveryFileAndEveryHostPasses) {
  const SecurityInitResult r = init_security(options(dir_));
  EXPECT_EQ(r.files.size(), 4u * 4u + 4u);  // four hosts (the observer too) and the shared documents
  for (const std::string host : {"vehicle", "base_station", "sim", "observer"}) {
    const HostSecurityFiles f = security_files(dir_, host);
    for (const auto& p : {f.identity_ca, f.permissions_ca, f.governance_xml, f.governance, f.certificate,
                          f.private_key, f.permissions_xml, f.permissions}) {
      EXPECT_TRUE(fs::is_regular_file(p)) << p;
    }
    EXPECT_EQ(mode_of(f.private_key), 0600u) << host;
    EXPECT_EQ(mode_of(dir_ / host), 0700u) << host;
    EXPECT_EQ(mode_of(f.certificate), 0644u) << host;
    EXPECT_EQ(check(host), "") << host;
    // What `openssl smime -sign -text` writes: multipart/signed with the text in clear.
    const std::string p7s = read(f.permissions);
    EXPECT_NE(p7s.find("multipart/signed"), std::string::npos);
    EXPECT_NE(p7s.find("Content-Type: text/plain"), std::string::npos);
    EXPECT_NE(p7s.find("CN=mav " + host + ",O=mav"), std::string::npos);
    EXPECT_NE(read(f.private_key).find("-----BEGIN PRIVATE KEY-----"), std::string::npos);
  }
  EXPECT_GT(r.not_after_unix_s - r.not_before_unix_s, 364 * 86400);
  // No temporary file is left behind.
  for (const auto& e : fs::recursive_directory_iterator(dir_)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  }
}

TEST_F(SecurityDir, InitNeverReplacesASetUnlessAsked) {
  SecurityInitOptions o = options(dir_);
  o.hosts = {"vehicle"};
  init_security(o);
  const std::string cert = read(security_files(dir_, "vehicle").certificate);
  try {
    init_security(o);
    FAIL() << "a second init replaced the set";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("already exists"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read(security_files(dir_, "vehicle").certificate), cert);
  o.overwrite = true;
  init_security(o);
  EXPECT_NE(read(security_files(dir_, "vehicle").certificate), cert);
  EXPECT_EQ(check("vehicle"), "");
}

TEST_F(SecurityDir, AFlippedByteInThePermissionsIsRefused) {
  init_security(options(dir_));
  const HostSecurityFiles f = security_files(dir_, "vehicle");
  // In the signed text: "<default>DENY" -> "<default>DENX"; keep the .xml copy in step.
  tamper(f.permissions, "<default>DENY", "<default>DENX");
  tamper(f.permissions_xml, "<default>DENY", "<default>DENX");
  const std::string e = check("vehicle");
  EXPECT_NE(e.find(f.permissions.string() + ": signature does not verify against " + f.permissions_ca.string()),
            std::string::npos)
      << e;
  EXPECT_EQ(check("base_station"), "");  // another host's documents are untouched
}

TEST_F(SecurityDir, ATamperedGovernanceIsRefusedForEveryHost) {
  init_security(options(dir_));
  const HostSecurityFiles f = security_files(dir_, "sim");
  tamper(f.governance, "<enable_join_access_control>true", "<enable_join_access_control>tru3");
  for (const std::string host : {"vehicle", "base_station", "sim"}) {
    EXPECT_NE(check(host).find("governance.p7s: signature does not verify"), std::string::npos) << check(host);
  }
}

TEST_F(SecurityDir, AnEditedReadableCopyIsReported) {
  init_security(options(dir_));
  const HostSecurityFiles f = security_files(dir_, "vehicle");
  tamper(f.permissions_xml, "<default>DENY", "<default>ALLO");
  EXPECT_NE(check("vehicle").find("permissions.xml: differs from the document signed in permissions.p7s"),
            std::string::npos)
      << check("vehicle");
}

TEST_F(SecurityDir, ExpiredAndNotYetValidCertificatesAreRefused) {
  const std::int64_t now = static_cast<std::int64_t>(std::time(nullptr));
  SecurityInitOptions o = options(dir_);
  o.not_before_unix_s = now - 10 * 86400;
  o.not_after_unix_s = now - 86400;
  init_security(o);
  const std::string expired = check("vehicle");
  EXPECT_NE(expired.find("certificate expired on"), std::string::npos) << expired;
  EXPECT_NE(expired.find(dir_.string()), std::string::npos) << expired;

  o.overwrite = true;
  o.not_before_unix_s = now + 86400;
  o.not_after_unix_s = now + 10 * 86400;
  init_security(o);
  EXPECT_NE(check("vehicle").find("certificate not valid yet"), std::string::npos) << check("vehicle");
}

TEST_F(SecurityDir, ACertificateOfAnotherSetIsRefused) {
  init_security(options(dir_));
  const fs::path other = dir_ / "other";
  SecurityInitOptions o = options(other);
  o.hosts = {"vehicle"};
  init_security(o);
  const HostSecurityFiles mine = security_files(dir_, "vehicle"), theirs = security_files(other, "vehicle");
  fs::copy_file(theirs.certificate, mine.certificate, fs::copy_options::overwrite_existing);
  const std::string e = check("vehicle");
  EXPECT_NE(e.find(mine.certificate.string() + ": not a valid identity issued by " + mine.identity_ca.string()),
            std::string::npos)
      << e;
  // The key alone swapped: the certificate is this set's again, the key is not its own.
  SecurityInitOptions again = options(dir_);
  again.overwrite = true;
  init_security(again);
  fs::copy_file(theirs.private_key, mine.private_key, fs::copy_options::overwrite_existing);
  ::chmod(mine.private_key.c_str(), 0600);
  EXPECT_NE(check("vehicle").find("key.pem: not the private key of"), std::string::npos) << check("vehicle");
}

TEST_F(SecurityDir, AReadableKeyAMissingFileAndABadHostAreRefused) {
  init_security(options(dir_));
  const HostSecurityFiles f = security_files(dir_, "vehicle");
  ::chmod(f.private_key.c_str(), 0644);
  EXPECT_NE(check("vehicle").find("key.pem: mode 0644 lets other users read the private key; expected 0600"),
            std::string::npos)
      << check("vehicle");
  ::chmod(f.private_key.c_str(), 0600);
  fs::remove(f.permissions);
  EXPECT_NE(check("vehicle").find(f.permissions.string() + ": missing"), std::string::npos) << check("vehicle");
  EXPECT_NE(check("../vehicle").find("got '../vehicle'"), std::string::npos);
  EXPECT_NE(check("").find("one of vehicle|base_station|sim|observer"), std::string::npos);
  EXPECT_NE(check_security_dir(dir_ / "nowhere", "vehicle").value_or("").find("not a directory"), std::string::npos);
}
