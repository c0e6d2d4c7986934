#pragma once
// `swarm keys`: the DDS-Security key material of a dds-swarm deployment, made with OpenSSL's
// library (libcrypto; no hand-written cryptography). Layout of the key directory and the
// identities: middleware/security.hpp; the governance and permissions rules: docs/security.md.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace swarm::cli {

/// Bad input to `swarm keys` (exit 2): an existing CA, a missing CA, a bad identity name.
class KeysError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// How discovery, liveliness and user data are protected (governance *_protection_kind).
enum class Protection { kSign, kEncrypt };
/// "sign" | "encrypt"; parse_protection throws KeysError otherwise.
const char* to_string(Protection p);
Protection parse_protection(const std::string& text);

struct KeyOptions {
  std::string organization = "dds-swarm";  ///< O= of every subject
  std::string country = "ZZ";              ///< C= of every subject (two letters)
  int days = 30;                           ///< validity of certificates and permissions
  /// [s] validity starts at now + this (default 5 min back, for clock skew; tests use it to
  /// make an expired certificate)
  long valid_from_s = -300;
  Protection protection = Protection::kSign;  ///< init only: written into the governance
};

/// The governance document (plain XML) for `protection`: join access control on, no
/// unauthenticated participants, discovery and liveliness protected, read/write access
/// control on every topic, submessages signed with origin authentication (receiver-specific
/// MACs: a reader that holds a writer's key still cannot forge that writer), user data signed
/// or encrypted.
std::string governance_xml(Protection protection);

/// The permissions document (plain XML) of `identity` ("sim" | "uav-<id>") with the RFC 2253
/// `subject`, valid over [not_before, not_after] ("YYYY-MM-DDTHH:MM:SS", UTC). Throws KeysError
/// for an invalid identity.
std::string permissions_xml(const std::string& identity, const std::string& subject,
                            const std::string& not_before, const std::string& not_after);

/// Creates `dir` (0700) with a new CA (ECDSA P-256, self-signed; ca.key.pem 0600), and the
/// signed governance. Throws KeysError if dir already holds a CA, std::runtime_error on I/O
/// or OpenSSL failure.
void init_keys(const std::filesystem::path& dir, const KeyOptions& options);

/// Issues `identity` from the CA in `dir`: <identity>.key.pem (0600), <identity>.cert.pem
/// (CN=identity, signed by the CA) and <identity>.permissions.p7s (signed by the CA); an
/// existing identity is replaced. Throws KeysError (no CA, bad identity), std::runtime_error.
void issue_key(const std::filesystem::path& dir, const std::string& identity,
               const KeyOptions& options);

/// A fresh key directory for one run: init_keys + issue_key for "sim" and "uav-<id>" of each
/// id. An existing `dir` is removed first.
void make_run_keys(const std::filesystem::path& dir, const std::vector<int>& uav_ids,
                   const KeyOptions& options);

}  // namespace swarm::cli

namespace swarm::cli {

/// `swarm keys init DIR` (identities empty) or `swarm keys issue DIR NAME...`: exit 0, or 2
/// with a message on stderr (KeysError, an existing CA, a missing one), 1 on I/O / OpenSSL
/// failure. Prints each file written.
int keys_command(bool init, const std::filesystem::path& dir,
                 const std::vector<std::string>& identities, const KeyOptions& options);

}  // namespace swarm::cli
