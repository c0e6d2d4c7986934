// SecurityOptions validation (middleware/security.hpp) on key material made by `swarm keys`
// (tools/swarm/keys.hpp): good files pass; a missing, unreadable, foreign, expired, mismatched
// or tampered file is refused with a message naming it; private keys are 0600; the
// permissions say what docs/security.md says.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>
#include <sstream>

#include "middleware/security.hpp"
#include "tests/support/test_dir.hpp"
#include "tools/swarm/keys.hpp"

namespace swarm::testing {
namespace {

namespace fs = std::filesystem;
namespace mw = swarm::middleware;
using cli::KeyOptions;

mw::SecurityOptions options(const fs::path& dir, const std::string& identity) {
  return mw::SecurityOptions{.keys_dir = dir.string(), .identity = identity};
}

// validate_security's message for `o` ("" = it passed).
std::string refusal(const mw::SecurityOptions& o) {
  try {
    mw::validate_security(o);
  } catch (const mw::SecurityError& e) {
    return e.what();
  }
  return "";
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

unsigned mode_of(const fs::path& p) {
  struct stat st{};
  EXPECT_EQ(::stat(p.c_str(), &st), 0) << p;
  return st.st_mode & 0777;
}

class SecurityOptionsTest : public ::testing::Test {
 protected:
  void SetUp() override { cli::make_run_keys(dir_ / "keys", {1, 2, 3}, KeyOptions{}); }
  fs::path keys() const { return dir_ / "keys"; }
  TestDir dir_;
};

TEST(SecurityIdentity, NamesAndPartitions) {
  EXPECT_EQ(mw::uav_identity(7), "uav-7");
  EXPECT_EQ(mw::uav_of_identity("uav-12"), 12);
  for (const char* bad : {"uav-", "uav-01", "uav--1", "uav-1x", "sim", "UAV-1", "uav-9999999999"}) {
    EXPECT_FALSE(mw::uav_of_identity(bad).has_value()) << bad;
  }
  EXPECT_TRUE(mw::is_valid_identity("sim"));
  EXPECT_FALSE(mw::is_valid_identity("../sim"));
  EXPECT_EQ(mw::identity_partition(3), "swarm/uav/3");
  EXPECT_EQ(mw::uav_of_partitions({"swarm/pose/to/2", "swarm/uav/3"}), 3);
  EXPECT_FALSE(mw::uav_of_partitions({"swarm/pose/to/2"}).has_value());
  EXPECT_FALSE(mw::uav_of_partitions({"swarm/uav/3", "swarm/uav/4"}).has_value());
  EXPECT_FALSE(mw::uav_of_partitions({"swarm/uav/*"}).has_value());
  EXPECT_FALSE(mw::uav_of_partitions({}).has_value());
}

TEST(SecurityIdentity, DisabledIsANoOp) {
  EXPECT_NO_THROW(mw::validate_security({}));
  EXPECT_TRUE(mw::security_properties({}).empty());
}

TEST_F(SecurityOptionsTest, RunKeysPassAndNameThePlugins) {
  for (const char* id : {"sim", "uav-1", "uav-2", "uav-3"}) {
    EXPECT_EQ(refusal(options(keys(), id)), "") << id;
  }
  const auto props = mw::security_properties(options(keys(), "uav-2"));
  std::map<std::string, std::string> m(props.begin(), props.end());
  EXPECT_EQ(m["dds.sec.auth.plugin"], "builtin.PKI-DH");
  EXPECT_EQ(m["dds.sec.access.plugin"], "builtin.Access-Permissions");
  EXPECT_EQ(m["dds.sec.crypto.plugin"], "builtin.AES-GCM-GMAC");
  EXPECT_EQ(m["dds.sec.auth.builtin.PKI-DH.identity_certificate"],
            "file://" + fs::absolute(keys() / "uav-2.cert.pem").string());
  EXPECT_EQ(m["dds.sec.access.builtin.Access-Permissions.permissions"],
            "file://" + fs::absolute(keys() / "uav-2.permissions.p7s").string());
}

TEST_F(SecurityOptionsTest, PrivateKeysAre0600) {
  EXPECT_EQ(mode_of(keys()), 0700u);
  for (const char* f : {"ca.key.pem", "sim.key.pem", "uav-1.key.pem", "uav-3.key.pem"}) {
    EXPECT_EQ(mode_of(keys() / f), 0600u) << f;
  }
  fs::permissions(keys() / "uav-1.key.pem", fs::perms::group_read, fs::perm_options::add);
  EXPECT_NE(refusal(options(keys(), "uav-1")).find("uav-1.key.pem: private key is accessible"), std::string::npos);
}

TEST_F(SecurityOptionsTest, MissingFilesAreNamed) {
  EXPECT_NE(refusal(options(keys(), "uav-4")).find("uav-4.cert.pem: missing"), std::string::npos);
  for (const char* f : {"ca.cert.pem", "governance.p7s", "uav-1.key.pem", "uav-1.permissions.p7s"}) {
    const fs::path saved = dir_ / "saved";
    fs::rename(keys() / f, saved);
    EXPECT_NE(refusal(options(keys(), "uav-1")).find(std::string(f) + ": missing"), std::string::npos) << f;
    fs::rename(saved, keys() / f);
  }
  EXPECT_NE(refusal(options(dir_ / "nowhere", "sim")).find("nowhere: missing"), std::string::npos);
  EXPECT_NE(refusal(options(keys(), "pilot")).find("'pilot'"), std::string::npos);
}

TEST_F(SecurityOptionsTest, UnreadableAndMalformedFilesAreNamed) {
  if (::geteuid() != 0) {  // root reads a 0000 file
    fs::permissions(keys() / "uav-2.cert.pem", fs::perms::none);
    EXPECT_NE(refusal(options(keys(), "uav-2")).find("uav-2.cert.pem: not readable"), std::string::npos);
  }
  std::ofstream(keys() / "uav-3.cert.pem") << "not a certificate\n";
  EXPECT_NE(refusal(options(keys(), "uav-3")).find("uav-3.cert.pem: not a PEM certificate"), std::string::npos);
  std::ofstream(keys() / "uav-1.key.pem") << "garbage\n";
  EXPECT_NE(refusal(options(keys(), "uav-1")).find("uav-1.key.pem: not an unencrypted PEM private key"),
            std::string::npos);
}

TEST_F(SecurityOptionsTest, ForeignCaIsRefused) {
  cli::make_run_keys(dir_ / "other", {1}, KeyOptions{});
  fs::copy_file(dir_ / "other" / "uav-1.cert.pem", keys() / "uav-1.cert.pem", fs::copy_options::overwrite_existing);
  const std::string why = refusal(options(keys(), "uav-1"));
  EXPECT_NE(why.find("uav-1.cert.pem: "), std::string::npos) << why;
  EXPECT_NE(why.find("not signed by the CA"), std::string::npos) << why;
  // A key that is not the certificate's.
  fs::copy_file(dir_ / "other" / "uav-1.cert.pem", dir_ / "other_cert.pem");
  cli::make_run_keys(dir_ / "third", {2}, KeyOptions{});
  fs::copy_file(dir_ / "third" / "uav-2.key.pem", keys() / "uav-2.key.pem", fs::copy_options::overwrite_existing);
  EXPECT_NE(refusal(options(keys(), "uav-2")).find("uav-2.key.pem: private key does not belong"), std::string::npos);
  // Governance and permissions signed by another CA.
  fs::copy_file(dir_ / "other" / "governance.p7s", keys() / "governance.p7s", fs::copy_options::overwrite_existing);
  EXPECT_NE(refusal(options(keys(), "uav-3")).find("governance.p7s: signature not valid"), std::string::npos);
}

TEST_F(SecurityOptionsTest, ExpiredAndNotYetValidAreRefused) {
  KeyOptions expired;
  expired.days = 1;
  expired.valid_from_s = -3 * 86400L;
  cli::issue_key(keys(), "uav-2", expired);
  EXPECT_NE(refusal(options(keys(), "uav-2")).find("uav-2.cert.pem: certificate has expired"), std::string::npos)
      << refusal(options(keys(), "uav-2"));
  KeyOptions future;
  future.valid_from_s = 86400L;
  cli::issue_key(keys(), "uav-3", future);
  EXPECT_NE(refusal(options(keys(), "uav-3")).find("uav-3.cert.pem: certificate is not yet valid"), std::string::npos)
      << refusal(options(keys(), "uav-3"));
}

TEST_F(SecurityOptionsTest, PermissionsOfAnotherIdentityOrTamperedAreRefused) {
  fs::copy_file(keys() / "uav-2.permissions.p7s", keys() / "uav-1.permissions.p7s", fs::copy_options::overwrite_existing);
  EXPECT_NE(refusal(options(keys(), "uav-1")).find("uav-1.permissions.p7s: permissions are for 'CN=uav-2"),
            std::string::npos) << refusal(options(keys(), "uav-1"));
  std::string text = slurp(keys() / "uav-3.permissions.p7s");
  const auto at = text.find("swarm/uav/3");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 11, "swarm/uav/*");
  std::ofstream(keys() / "uav-3.permissions.p7s") << text;
  EXPECT_NE(refusal(options(keys(), "uav-3")).find("uav-3.permissions.p7s: signature not valid"), std::string::npos);
  fs::copy_file(keys() / "uav-1.cert.pem", keys() / "sim.cert.pem", fs::copy_options::overwrite_existing);
  EXPECT_NE(refusal(options(keys(), "sim")).find("certificate is for 'uav-1', not for 'sim'"), std::string::npos);
}

TEST_F(SecurityOptionsTest, KeysInitRefusesAnExistingCa) {
  EXPECT_THROW(cli::init_keys(keys(), KeyOptions{}), cli::KeysError);
  EXPECT_THROW(cli::issue_key(dir_ / "empty", "uav-1", KeyOptions{}), cli::KeysError);
  EXPECT_THROW(cli::issue_key(keys(), "uav-x", KeyOptions{}), cli::KeysError);
}

TEST(SecurityDocuments, PermissionsFollowTheDesign) {
  const std::string sim = cli::permissions_xml("sim", "CN=sim,O=dds-swarm,C=ZZ", "2026-01-01T00:00:00",
                                               "2027-01-01T00:00:00");
  EXPECT_NE(sim.find("<publish><topics><topic>swarm/scenario_info</topic><topic>swarm/run_status</topic>"
                     "<topic>swarm/tick_info</topic><topic>swarm/uav_state/*</topic>"),
            std::string::npos) << sim;
  EXPECT_NE(sim.find("<subscribe><topics><topic>swarm/target_distances</topic><topic>swarm/control</topic>"
                     "<topic>swarm/agent_status</topic></topics><partitions><partition>swarm/uav/*</partition>"),
            std::string::npos) << sim;
  const std::string uav = cli::permissions_xml("uav-2", "CN=uav-2,O=dds-swarm,C=ZZ", "2026-01-01T00:00:00",
                                               "2027-01-01T00:00:00");
  EXPECT_NE(uav.find("<publish><topics><topic>swarm/target_distances</topic><topic>swarm/control</topic>"
                     "<topic>swarm/agent_status</topic></topics><partitions><partition>swarm/uav/2</partition>"
                     "</partitions></publish>"),
            std::string::npos) << uav;
  EXPECT_NE(uav.find("<publish><topics><topic>swarm/pose</topic></topics><partitions><partition>swarm/uav/2"
                     "</partition><partition>swarm/pose/to/*</partition>"),
            std::string::npos) << uav;
  EXPECT_NE(uav.find("<subscribe><topics><topic>swarm/pose</topic></topics><partitions><partition>"
                     "swarm/pose/to/2</partition>"),
            std::string::npos) << uav;
  EXPECT_NE(uav.find("<topic>swarm/uav_state/2</topic>"), std::string::npos) << uav;
  EXPECT_EQ(uav.find("swarm/uav_state/*"), std::string::npos) << uav;
  EXPECT_EQ(uav.find("<publish><topics><topic>swarm/tick_info"), std::string::npos) << uav;
  EXPECT_NE(uav.find("<default>DENY</default>"), std::string::npos);
  for (auto p : {cli::Protection::kSign, cli::Protection::kEncrypt}) {
    const std::string g = cli::governance_xml(p);
    const std::string kind = p == cli::Protection::kSign ? "SIGN" : "ENCRYPT";
    EXPECT_NE(g.find("<enable_join_access_control>true</enable_join_access_control>"), std::string::npos);
    EXPECT_NE(g.find("<allow_unauthenticated_participants>false</allow_unauthenticated_participants>"),
              std::string::npos);
    EXPECT_NE(g.find("<data_protection_kind>" + kind + "</data_protection_kind>"), std::string::npos);
    EXPECT_NE(g.find("<discovery_protection_kind>" + kind + "</discovery_protection_kind>"), std::string::npos);
  }
}

}  // namespace
}  // namespace swarm::testing
