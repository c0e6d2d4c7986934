#pragma once
// DDS-Security options of a dds-swarm process (no Fast DDS here, no OpenSSL in this header):
// which key directory, which identity, the files that identity uses, their validation with
// OpenSSL before any participant exists, and the participant properties that switch on Fast
// DDS's builtin plugins (PKI-DH, Access-Permissions, AES-GCM-GMAC). Design: docs/security.md.
//
// Key directory layout (written by `swarm keys`, tools/swarm/keys.hpp):
//   ca.cert.pem                 the CA (identity CA = permissions CA), public
//   ca.key.pem                  its private key (0600); only `swarm keys issue` reads it
//   governance.p7s              the domain governance, S/MIME signed by the CA
//   <identity>.cert.pem         the identity's certificate, CN=<identity>, signed by the CA
//   <identity>.key.pem          its private key (0600)
//   <identity>.permissions.p7s  its permissions, S/MIME signed by the CA
// Identities: "sim" (swarm-sim) and "uav-<id>" (the agent of UAV <id>).

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace swarm::middleware {

/// A key, certificate, governance or permissions file that is missing, unreadable, malformed,
/// expired, not yet valid, not signed by the CA or not matching: the message names the file.
class SecurityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SecurityOptions {
  std::string keys_dir;  ///< empty = no DDS Security (plain mode)
  std::string identity;  ///< "sim" | "uav-<id>"; set by the process, not by a flag
  bool enabled() const { return !keys_dir.empty(); }
};

inline constexpr const char* kSimIdentity = "sim";
/// "uav-<id>".
std::string uav_identity(int uav_id);
/// <id> of "uav-<id>" (a decimal id without sign or leading zeros), else std::nullopt.
std::optional<int> uav_of_identity(std::string_view identity);
/// True for "sim" and every "uav-<id>".
bool is_valid_identity(std::string_view identity);

/// Absolute paths of the files one identity uses.
struct SecurityFiles {
  std::string ca_cert, governance, cert, key, permissions;
};
/// The files of options.identity in options.keys_dir (not checked). Throws SecurityError if
/// the identity is not valid.
SecurityFiles security_files(const SecurityOptions& options);

/// Checks, with OpenSSL, before a participant is created: every file of security_files()
/// exists and is readable; the CA certificate parses; the identity certificate parses, is
/// signed by that CA and valid now; its subject's CN is the identity; the private key parses
/// and belongs to the certificate and is not readable by group or others; governance and
/// permissions are S/MIME documents signed by the CA, and the permissions' subject is the
/// certificate's. Throws SecurityError naming the file and what is wrong; no-op if !enabled().
void validate_security(const SecurityOptions& options);

/// The DomainParticipant properties (name, value) for `options` (validated first, throws as
/// validate_security); empty if !enabled().
std::vector<std::pair<std::string, std::string>> security_properties(
    const SecurityOptions& options);

// ---- the per-UAV identity check (docs/security.md "UAV j cannot publish as UAV k") ----

/// Partition of every agent-topic writer of "uav-<id>": "swarm/uav/<id>". The permissions of
/// uav-<id> allow it to publish agent topics only there.
std::string identity_partition(int uav_id);
/// Partition of every agent-topic reader in secure mode: "swarm/uav/*" (matches every UAV's).
inline constexpr const char* kIdentityReaderPartition = "swarm/uav/*";
/// The UAV id of a writer from its partitions: the id of its one "swarm/uav/<id>" partition;
/// std::nullopt if it has none, several, or a malformed one.
std::optional<int> uav_of_partitions(const std::vector<std::string>& partitions);

}  // namespace swarm::middleware
