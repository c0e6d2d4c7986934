#include "tools/swarm/keys.hpp"

#include <fcntl.h>
#include <openssl/bio.h>
#include <openssl/bn.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstring>
#include <iostream>
#include <ctime>
#include <memory>
#include <optional>
#include <sstream>

#include "common/exit_code.hpp"
#include "middleware/security.hpp"
#include "middleware/topic_table.hpp"
#include "middleware/transport_options.hpp"

namespace swarm::cli {

namespace fs = std::filesystem;
namespace mw = swarm::middleware;

namespace {

template <class T, void (*F)(T*)>
struct Free {
  void operator()(T* p) const noexcept { F(p); }
};
using BioPtr = std::unique_ptr<BIO, Free<BIO, BIO_free_all>>;
using X509Ptr = std::unique_ptr<X509, Free<X509, X509_free>>;
using KeyPtr = std::unique_ptr<EVP_PKEY, Free<EVP_PKEY, EVP_PKEY_free>>;
using Pkcs7Ptr = std::unique_ptr<PKCS7, Free<PKCS7, PKCS7_free>>;
using BnPtr = std::unique_ptr<BIGNUM, Free<BIGNUM, BN_free>>;

[[noreturn]] void openssl_fail(const std::string& what) {
  const unsigned long e = ERR_get_error();
  ERR_clear_error();
  char buf[256] = "unknown error";
  if (e != 0) ERR_error_string_n(e, buf, sizeof buf);
  throw std::runtime_error("OpenSSL: " + what + ": " + buf);
}

void check(int ok, const std::string& what) {
  if (ok != 1) openssl_fail(what);
}

// Writes `text` to `path` with permissions `mode` (also when the file existed).
void write_file(const fs::path& path, const std::string& text, mode_t mode) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, mode);
  if (fd < 0) throw std::runtime_error("cannot write " + path.string() + ": " + std::strerror(errno));
  bool ok = ::fchmod(fd, mode) == 0;
  for (std::size_t done = 0; ok && done < text.size();) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    ok = n > 0;
    if (ok) done += static_cast<std::size_t>(n);
  }
  ok = (::close(fd) == 0) && ok;
  if (!ok) throw std::runtime_error("cannot write " + path.string() + ": " + std::strerror(errno));
}

std::string bio_text(BIO* bio) {
  char* data = nullptr;
  const long n = BIO_get_mem_data(bio, &data);
  return std::string(data, static_cast<std::size_t>(n));
}

std::string key_pem(EVP_PKEY* key) {
  BioPtr mem(BIO_new(BIO_s_mem()));
  check(PEM_write_bio_PrivateKey(mem.get(), key, nullptr, nullptr, 0, nullptr, nullptr), "write key");
  return bio_text(mem.get());
}

std::string cert_pem(X509* cert) {
  BioPtr mem(BIO_new(BIO_s_mem()));
  check(PEM_write_bio_X509(mem.get(), cert), "write certificate");
  return bio_text(mem.get());
}

KeyPtr new_p256_key() {
  KeyPtr key(EVP_EC_gen("P-256"));
  if (!key) openssl_fail("ECDSA P-256 key generation");
  return key;
}

void add_ext(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  X509_EXTENSION* ext = X509V3_EXT_conf_nid(nullptr, &ctx, nid, value);
  if (ext == nullptr) openssl_fail(std::string("extension ") + value);
  const int ok = X509_add_ext(cert, ext, -1);
  X509_EXTENSION_free(ext);
  check(ok, "add extension");
}

// A certificate for `cn` with `key`'s public key, signed by (issuer, issuer_key); self-signed
// when issuer is null (then it is a CA).
X509Ptr make_cert(const std::string& cn, EVP_PKEY* key, X509* issuer, EVP_PKEY* issuer_key,
                  const KeyOptions& o) {
  X509Ptr cert(X509_new());
  if (!cert) openssl_fail("X509_new");
  check(X509_set_version(cert.get(), 2), "version");
  BnPtr serial(BN_new());
  check(BN_rand(serial.get(), 63, BN_RAND_TOP_ANY, BN_RAND_BOTTOM_ANY), "serial");
  if (BN_to_ASN1_INTEGER(serial.get(), X509_get_serialNumber(cert.get())) == nullptr) openssl_fail("serial");
  const std::time_t now = std::time(nullptr);
  std::time_t from = now + o.valid_from_s;
  if (X509_time_adj_ex(X509_getm_notBefore(cert.get()), 0, 0, &from) == nullptr ||
      X509_time_adj_ex(X509_getm_notAfter(cert.get()), o.days, 0, &from) == nullptr) {
    openssl_fail("validity");
  }
  X509_NAME* name = X509_get_subject_name(cert.get());
  const auto add = [name](const char* field, const std::string& v) {
    check(X509_NAME_add_entry_by_txt(name, field, MBSTRING_UTF8,
                                     reinterpret_cast<const unsigned char*>(v.c_str()), -1, -1, 0),
          std::string("subject ") + field);
  };
  add("C", o.country);
  add("O", o.organization);
  add("CN", cn);
  X509* signer = issuer != nullptr ? issuer : cert.get();
  check(X509_set_issuer_name(cert.get(), X509_get_subject_name(signer)), "issuer");
  check(X509_set_pubkey(cert.get(), key), "public key");
  add_ext(cert.get(), signer, NID_subject_key_identifier, "hash");
  if (issuer == nullptr) {
    add_ext(cert.get(), signer, NID_basic_constraints, "critical,CA:TRUE");
    // digitalSignature: the CA also signs the governance and permissions (S/MIME).
    add_ext(cert.get(), signer, NID_key_usage, "critical,keyCertSign,cRLSign,digitalSignature");
  } else {
    add_ext(cert.get(), signer, NID_authority_key_identifier, "keyid:always");
    add_ext(cert.get(), signer, NID_basic_constraints, "critical,CA:FALSE");
    add_ext(cert.get(), signer, NID_key_usage, "critical,digitalSignature,keyAgreement");
  }
  if (X509_sign(cert.get(), issuer_key != nullptr ? issuer_key : key, EVP_sha256()) <= 0) {
    openssl_fail("sign certificate");
  }
  return cert;
}

// `document` as S/MIME (detached, text), signed by the CA: what `openssl smime -sign -text` writes.
std::string smime_sign(const std::string& document, X509* ca, EVP_PKEY* ca_key) {
  BioPtr in(BIO_new_mem_buf(document.data(), static_cast<int>(document.size())));
  const int flags = PKCS7_DETACHED | PKCS7_TEXT | PKCS7_STREAM;
  Pkcs7Ptr p7(PKCS7_sign(ca, ca_key, nullptr, in.get(), flags));
  if (!p7) openssl_fail("S/MIME sign");
  BioPtr out(BIO_new(BIO_s_mem()));
  check(SMIME_write_PKCS7(out.get(), p7.get(), in.get(), flags), "S/MIME write");
  return bio_text(out.get());
}

std::string subject_rfc2253(X509* cert) {
  BioPtr mem(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(mem.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253);
  return bio_text(mem.get());
}

std::string utc(std::time_t t) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

X509Ptr read_cert(const fs::path& file) {
  BioPtr bio(BIO_new_file(file.c_str(), "r"));
  X509Ptr cert(bio ? PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr) : nullptr);
  if (!cert) {
    ERR_clear_error();
    throw KeysError(file.string() + ": no CA certificate (run `swarm keys init` first)");
  }
  return cert;
}

KeyPtr read_key(const fs::path& file) {
  BioPtr bio(BIO_new_file(file.c_str(), "r"));
  KeyPtr key(bio ? PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr) : nullptr);
  if (!key) {
    ERR_clear_error();
    throw KeysError(file.string() + ": no CA private key (run `swarm keys init` first)");
  }
  return key;
}

// ---- XML

std::string tags(const char* outer, const char* inner, const std::vector<std::string>& items) {
  std::string s = std::string("<") + outer + ">";
  for (const auto& i : items) s += std::string("<") + inner + ">" + i + "</" + inner + ">";
  return s + "</" + outer + ">";
}

// One <publish> or <subscribe> criteria: topics, and partitions (none = the default one).
std::string criteria(const char* kind, const std::vector<std::string>& topics,
                     const std::vector<std::string>& partitions = {}) {
  std::string s = std::string("\n      <") + kind + ">" + tags("topics", "topic", topics);
  if (!partitions.empty()) s += tags("partitions", "partition", partitions);
  return s + "</" + kind + ">";
}

std::string allow_rule(const std::string& body) {
  return "\n    <allow_rule>\n      <domains><id_range><min>0</min><max>" +
         std::to_string(mw::kMaxDomainId) + "</max></id_range></domains>" + body +
         "\n    </allow_rule>";
}

struct TopicSets {
  std::vector<std::string> sim, agent;  // topics written by the sim / by agents (not Pose)
};

TopicSets topic_sets() {
  TopicSets s;
  for (const mw::TopicSpec& t : mw::kTopics) {
    std::string name = t.name;
    if (t.per_uav_topic) name += "/*";
    if (std::string(t.from) == "sim") {
      s.sim.push_back(name);
    } else if (t.id != mw::TopicId::kPose) {
      s.agent.push_back(name);
    }
  }
  return s;
}

std::string sim_rules() {
  const TopicSets t = topic_sets();
  return allow_rule(criteria("publish", t.sim) +
                    criteria("subscribe", t.agent, {mw::kIdentityReaderPartition}));
}

std::string uav_rules(int id) {
  const TopicSets t = topic_sets();
  const std::string own = mw::identity_partition(id);
  const std::string pose = mw::topic_name(mw::TopicId::kPose);
  std::vector<std::string> sim_topics;  // every sim topic, UavState only its own
  for (const std::string& name : t.sim) {
    const bool per_uav = name.size() > 2 && name.compare(name.size() - 2, 2, "/*") == 0;
    sim_topics.push_back(per_uav ? name.substr(0, name.size() - 1) + std::to_string(id) : name);
  }
  return allow_rule(criteria("publish", t.agent, {own}) +
                    criteria("subscribe", t.agent, {mw::kIdentityReaderPartition})) +
         allow_rule(criteria("publish", {pose}, {own, std::string(mw::kPosePartitionPrefix) + "*"}) +
                    criteria("subscribe", {pose}, {mw::kPosePartitionPrefix + std::to_string(id)})) +
         allow_rule(criteria("subscribe", sim_topics));
}

}  // namespace

const char* to_string(Protection p) { return p == Protection::kSign ? "sign" : "encrypt"; }

Protection parse_protection(const std::string& text) {
  if (text == "sign") return Protection::kSign;
  if (text == "encrypt") return Protection::kEncrypt;
  throw KeysError("protection must be 'sign' or 'encrypt', got '" + text + "'");
}

std::string governance_xml(Protection protection) {
  const std::string kind = protection == Protection::kSign ? "SIGN" : "ENCRYPT";
  std::ostringstream s;
  s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
       "xsi:noNamespaceSchemaLocation=\"omg_shared_ca_governance.xsd\">\n"
    << "  <domain_access_rules>\n    <domain_rule>\n"
    << "      <domains><id_range><min>0</min><max>" << mw::kMaxDomainId << "</max></id_range></domains>\n"
    << "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
    << "      <enable_join_access_control>true</enable_join_access_control>\n"
    << "      <discovery_protection_kind>" << kind << "</discovery_protection_kind>\n"
    << "      <liveliness_protection_kind>" << kind << "</liveliness_protection_kind>\n"
    << "      <rtps_protection_kind>NONE</rtps_protection_kind>\n"
    << "      <topic_access_rules>\n        <topic_rule>\n"
    << "          <topic_expression>*</topic_expression>\n"
    << "          <enable_discovery_protection>true</enable_discovery_protection>\n"
    << "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
    << "          <enable_read_access_control>true</enable_read_access_control>\n"
    << "          <enable_write_access_control>true</enable_write_access_control>\n"
    << "          <metadata_protection_kind>SIGN_WITH_ORIGIN_AUTHENTICATION</metadata_protection_kind>\n"
    << "          <data_protection_kind>" << kind << "</data_protection_kind>\n"
    << "        </topic_rule>\n      </topic_access_rules>\n"
    << "    </domain_rule>\n  </domain_access_rules>\n</dds>\n";
  return s.str();
}

std::string permissions_xml(const std::string& identity, const std::string& subject,
                            const std::string& not_before, const std::string& not_after) {
  std::string rules;
  if (identity == mw::kSimIdentity) {
    rules = sim_rules();
  } else if (const auto id = mw::uav_of_identity(identity)) {
    rules = uav_rules(*id);
  } else {
    throw KeysError("identity '" + identity + "' is not 'sim' or 'uav-<id>'");
  }
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
         "xsi:noNamespaceSchemaLocation=\"omg_shared_ca_permissions.xsd\">\n"
         "  <permissions>\n  <grant name=\"" + identity + "\">\n    <subject_name>" + subject +
         "</subject_name>\n    <validity><not_before>" + not_before + "</not_before><not_after>" +
         not_after + "</not_after></validity>" + rules +
         "\n    <default>DENY</default>\n  </grant>\n  </permissions>\n</dds>\n";
}

void init_keys(const fs::path& dir, const KeyOptions& o) {
  if (o.country.size() != 2) throw KeysError("country must be two letters, got '" + o.country + "'");
  if (o.days < 1) throw KeysError("days must be at least 1");
  if (fs::exists(dir / "ca.key.pem")) {
    throw KeysError((dir / "ca.key.pem").string() + " exists: this folder already has a CA");
  }
  fs::create_directories(dir);
  fs::permissions(dir, fs::perms::owner_all, fs::perm_options::replace);
  KeyPtr key = new_p256_key();
  X509Ptr ca = make_cert("dds-swarm CA", key.get(), nullptr, nullptr, o);
  write_file(dir / "ca.key.pem", key_pem(key.get()), 0600);
  write_file(dir / "ca.cert.pem", cert_pem(ca.get()), 0644);
  const std::string governance = governance_xml(o.protection);
  write_file(dir / "governance.xml", governance, 0644);
  write_file(dir / "governance.p7s", smime_sign(governance, ca.get(), key.get()), 0644);
}

void issue_key(const fs::path& dir, const std::string& identity, const KeyOptions& o) {
  if (!mw::is_valid_identity(identity)) {
    throw KeysError("identity '" + identity + "' is not 'sim' or 'uav-<id>'");
  }
  if (o.days < 1) throw KeysError("days must be at least 1");
  X509Ptr ca = read_cert(dir / "ca.cert.pem");
  KeyPtr ca_key = read_key(dir / "ca.key.pem");
  KeyPtr key = new_p256_key();
  X509Ptr cert = make_cert(identity, key.get(), ca.get(), ca_key.get(), o);
  const std::time_t from = std::time(nullptr) + o.valid_from_s;
  const std::string permissions = permissions_xml(identity, subject_rfc2253(cert.get()),
                                                  utc(from), utc(from + o.days * 86400L));
  write_file(dir / (identity + ".key.pem"), key_pem(key.get()), 0600);
  write_file(dir / (identity + ".cert.pem"), cert_pem(cert.get()), 0644);
  write_file(dir / (identity + ".permissions.xml"), permissions, 0644);
  write_file(dir / (identity + ".permissions.p7s"), smime_sign(permissions, ca.get(), ca_key.get()),
             0644);
}

void make_run_keys(const fs::path& dir, const std::vector<int>& uav_ids, const KeyOptions& o) {
  fs::remove_all(dir);
  init_keys(dir, o);
  issue_key(dir, mw::kSimIdentity, o);
  for (int id : uav_ids) issue_key(dir, mw::uav_identity(id), o);
}

}  // namespace swarm::cli

namespace swarm::cli {

int keys_command(bool init, const fs::path& dir, const std::vector<std::string>& identities,
                 const KeyOptions& options) {
  try {
    if (init) {
      init_keys(dir, options);
      std::cout << "CA and governance (" << to_string(options.protection) << ") in " << dir.string()
                << ": ca.cert.pem, ca.key.pem (keep it secret), governance.xml, governance.p7s\n";
      return kExitOk;
    }
    for (const std::string& identity : identities) {
      issue_key(dir, identity, options);
      std::cout << identity << ": " << (dir / (identity + ".cert.pem")).string() << ", "
                << identity << ".key.pem, " << identity << ".permissions.p7s\n";
    }
    return kExitOk;
  } catch (const KeysError& e) {
    std::cerr << "swarm keys: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "swarm keys: " << e.what() << "\n";
    return kExitFailure;
  }
}

}  // namespace swarm::cli
