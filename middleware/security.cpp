#include "middleware/security.hpp"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>
#include <sys/stat.h>

#include <charconv>
#include <ctime>
#include <filesystem>
#include <memory>

namespace swarm::middleware {

namespace {

template <class T, void (*F)(T*)>
struct Free {
  void operator()(T* p) const noexcept { F(p); }
};
using BioPtr = std::unique_ptr<BIO, Free<BIO, BIO_free_all>>;
using X509Ptr = std::unique_ptr<X509, Free<X509, X509_free>>;
using KeyPtr = std::unique_ptr<EVP_PKEY, Free<EVP_PKEY, EVP_PKEY_free>>;
using StorePtr = std::unique_ptr<X509_STORE, Free<X509_STORE, X509_STORE_free>>;
using StoreCtxPtr = std::unique_ptr<X509_STORE_CTX, Free<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7Ptr = std::unique_ptr<PKCS7, Free<PKCS7, PKCS7_free>>;

// The oldest OpenSSL error as text (and the queue cleared), or `fallback`.
std::string openssl_error(const char* fallback) {
  const unsigned long e = ERR_get_error();
  ERR_clear_error();
  if (e == 0) return fallback;
  char buf[256];
  ERR_error_string_n(e, buf, sizeof buf);
  return buf;
}

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  throw SecurityError("DDS Security: " + file + ": " + what);
}

BioPtr open_readable(const std::string& file) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) fail(file, "missing");
  if (!std::filesystem::is_regular_file(file, ec)) fail(file, "not a regular file");
  BioPtr bio(BIO_new_file(file.c_str(), "r"));
  if (!bio) {
    ERR_clear_error();
    fail(file, "not readable");
  }
  return bio;
}

X509Ptr load_cert(const std::string& file) {
  BioPtr bio = open_readable(file);
  X509Ptr cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert) fail(file, "not a PEM certificate (" + openssl_error("parse error") + ")");
  return cert;
}

std::string subject_rfc2253(const X509* cert) {
  BioPtr mem(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(mem.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long n = BIO_get_mem_data(mem.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

std::string common_name(const X509* cert) {
  const X509_NAME* name = X509_get_subject_name(cert);
  const int i = X509_NAME_get_index_by_NID(name, NID_commonName, -1);
  if (i < 0) return {};
  const ASN1_STRING* s = X509_NAME_ENTRY_get_data(X509_NAME_get_entry(name, i));
  return std::string(reinterpret_cast<const char*>(ASN1_STRING_get0_data(s)),
                     static_cast<std::size_t>(ASN1_STRING_length(s)));
}

StorePtr store_of(const X509* ca) {
  StorePtr store(X509_STORE_new());
  if (!store || X509_STORE_add_cert(store.get(), const_cast<X509*>(ca)) != 1) {
    throw SecurityError("DDS Security: cannot build an OpenSSL certificate store (" +
                        openssl_error("out of memory") + ")");
  }
  return store;
}

void check_ca(const X509* ca, const std::string& file) {
  if (X509_cmp_current_time(X509_get0_notAfter(ca)) <= 0) fail(file, "the CA certificate has expired");
  if (X509_cmp_current_time(X509_get0_notBefore(ca)) >= 0) fail(file, "the CA certificate is not yet valid");
}

// The identity certificate is signed by the CA, valid now, and names `identity`.
void check_identity_cert(X509_STORE* store, X509* cert, const SecurityFiles& f,
                         const std::string& identity) {
  StoreCtxPtr ctx(X509_STORE_CTX_new());
  if (!ctx || X509_STORE_CTX_init(ctx.get(), store, cert, nullptr) != 1) {
    throw SecurityError("DDS Security: cannot verify " + f.cert + " (" + openssl_error("?") + ")");
  }
  if (X509_verify_cert(ctx.get()) != 1) {
    const int err = X509_STORE_CTX_get_error(ctx.get());
    ERR_clear_error();
    std::string why = X509_verify_cert_error_string(err);
    if (err == X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT_LOCALLY ||
        err == X509_V_ERR_UNABLE_TO_VERIFY_LEAF_SIGNATURE || err == X509_V_ERR_CERT_SIGNATURE_FAILURE) {
      why += ": not signed by the CA " + f.ca_cert;
    }
    fail(f.cert, why);
  }
  if (common_name(cert) != identity) {
    fail(f.cert, "certificate is for '" + common_name(cert) + "', not for '" + identity + "'");
  }
}

void check_private_key(X509* cert, const SecurityFiles& f) {
  struct stat st{};
  BioPtr bio = open_readable(f.key);
  if (::stat(f.key.c_str(), &st) == 0 && (st.st_mode & 077) != 0) {
    fail(f.key, "private key is accessible by group or others (chmod 600 it)");
  }
  KeyPtr key(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr));
  if (!key) fail(f.key, "not an unencrypted PEM private key (" + openssl_error("parse error") + ")");
  if (X509_check_private_key(cert, key.get()) != 1) {
    ERR_clear_error();
    fail(f.key, "private key does not belong to " + f.cert);
  }
}

// The signed content of an S/MIME file verified against the CA, as Fast DDS reads it.
std::string verified_smime(X509_STORE* store, const std::string& file, const std::string& ca_file) {
  BioPtr in = open_readable(file);
  BIO* raw_indata = nullptr;
  Pkcs7Ptr p7(SMIME_read_PKCS7(in.get(), &raw_indata));
  BioPtr indata(raw_indata);
  if (!p7) fail(file, "not an S/MIME signed document (" + openssl_error("parse error") + ")");
  BioPtr out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store, indata.get(), out.get(), PKCS7_TEXT) != 1) {
    fail(file, "signature not valid for the CA " + ca_file + " (" + openssl_error("verify error") + ")");
  }
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

std::string xml_element(const std::string& text, const std::string& tag) {
  const std::string open = "<" + tag + ">", close = "</" + tag + ">";
  const auto a = text.find(open);
  if (a == std::string::npos) return {};
  const auto b = text.find(close, a);
  if (b == std::string::npos) return {};
  return text.substr(a + open.size(), b - a - open.size());
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

void check_permissions(const std::string& text, const X509* cert, const SecurityFiles& f) {
  const std::string subject = xml_element(text, "subject_name");
  if (subject != subject_rfc2253(cert)) {
    fail(f.permissions, "permissions are for '" + subject + "', the certificate " + f.cert +
                            " is '" + subject_rfc2253(cert) + "'");
  }
  const std::string now = utc_now(), from = xml_element(text, "not_before"),
                    to = xml_element(text, "not_after");
  if (from.empty() || to.empty()) fail(f.permissions, "no <validity> with not_before / not_after");
  if (now < from) fail(f.permissions, "permissions not valid before " + from + " UTC");
  if (now > to) fail(f.permissions, "permissions expired at " + to + " UTC");
}

std::string file_uri(const std::string& path) { return "file://" + path; }

}  // namespace

std::string uav_identity(int uav_id) { return "uav-" + std::to_string(uav_id); }

std::optional<int> uav_of_identity(std::string_view identity) {
  constexpr std::string_view prefix = "uav-";
  if (identity.substr(0, prefix.size()) != prefix) return std::nullopt;
  const std::string_view digits = identity.substr(prefix.size());
  if (digits.empty() || digits.size() > 9 || (digits.size() > 1 && digits[0] == '0')) return std::nullopt;
  for (char c : digits) {
    if (c < '0' || c > '9') return std::nullopt;
  }
  int id = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), id);
  if (ec != std::errc() || end != digits.data() + digits.size()) return std::nullopt;
  return id;
}

bool is_valid_identity(std::string_view identity) {
  return identity == kSimIdentity || uav_of_identity(identity).has_value();
}

SecurityFiles security_files(const SecurityOptions& o) {
  if (!is_valid_identity(o.identity)) {
    throw SecurityError("DDS Security: identity '" + o.identity + "' is not 'sim' or 'uav-<id>'");
  }
  const std::filesystem::path dir = std::filesystem::absolute(o.keys_dir);
  const auto at = [&dir](const std::string& name) { return (dir / name).string(); };
  return SecurityFiles{.ca_cert = at("ca.cert.pem"),
                       .governance = at("governance.p7s"),
                       .cert = at(o.identity + ".cert.pem"),
                       .key = at(o.identity + ".key.pem"),
                       .permissions = at(o.identity + ".permissions.p7s")};
}

void validate_security(const SecurityOptions& options) {
  if (!options.enabled()) return;
  std::error_code ec;
  if (!std::filesystem::is_directory(options.keys_dir, ec)) {
    throw SecurityError("DDS Security: key directory " + options.keys_dir + ": missing");
  }
  const SecurityFiles f = security_files(options);
  const X509Ptr ca = load_cert(f.ca_cert);
  check_ca(ca.get(), f.ca_cert);
  const StorePtr store = store_of(ca.get());
  const X509Ptr cert = load_cert(f.cert);
  check_identity_cert(store.get(), cert.get(), f, options.identity);
  check_private_key(cert.get(), f);
  verified_smime(store.get(), f.governance, f.ca_cert);
  check_permissions(verified_smime(store.get(), f.permissions, f.ca_cert), cert.get(), f);
}

std::vector<std::pair<std::string, std::string>> security_properties(const SecurityOptions& options) {
  if (!options.enabled()) return {};
  validate_security(options);
  const SecurityFiles f = security_files(options);
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  return {{"dds.sec.auth.plugin", "builtin.PKI-DH"},
          {auth + "identity_ca", file_uri(f.ca_cert)},
          {auth + "identity_certificate", file_uri(f.cert)},
          {auth + "private_key", file_uri(f.key)},
          {"dds.sec.access.plugin", "builtin.Access-Permissions"},
          {access + "permissions_ca", file_uri(f.ca_cert)},
          {access + "governance", file_uri(f.governance)},
          {access + "permissions", file_uri(f.permissions)},
          {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"}};
}

std::string identity_partition(int uav_id) { return "swarm/uav/" + std::to_string(uav_id); }

std::optional<int> uav_of_partitions(const std::vector<std::string>& partitions) {
  constexpr std::string_view prefix = "swarm/uav/";
  std::optional<int> found;
  for (const std::string& p : partitions) {
    if (std::string_view(p).substr(0, prefix.size()) != prefix) continue;
    const auto id = uav_of_identity("uav-" + p.substr(prefix.size()));
    if (!id || found) return std::nullopt;  // malformed, or a second identity partition
    found = id;
  }
  return found;
}

}  // namespace swarm::middleware
