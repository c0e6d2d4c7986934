#pragma once
// `swarm compose SCENARIO`: a Docker Compose file that runs the scenario as one container per
// process — a `sim` service (swarm-sim) and one `uav-<id>` service (swarm-agent) per UAV —
// on one compose network. Accepted by Debian's docker-compose 1.29 and by `docker compose`
// v2 (no `version:` key: the Compose Specification).
//
// Network (docs/docker.md):
//   - by default a bridge network with `internal: true` (no route off the host, no NAT) and a
//     fixed IPAM subnet (--subnet, default 10.210.0.0/24): gateway .1, sim .2, the agents
//     .3, .4, ... in id order;
//   - every process gets --dds-interface <its own address> (UDPv4 whitelisted to that one
//     interface) and --dds-peer <address> for every other container: static unicast discovery
//     (multicast does not cross Docker's internal bridge), one participant per container
//     (--dds-max-participants 1). No SHM between containers.
//   - --external-network NAME (explicit only) attaches to an existing network instead, e.g. a
//     macvlan network on a real NIC; the addresses still come from --subnet.
// Outputs: the sim writes trajectory.csv and summary.json to /out, a bind mount of --out
// (default out/<scenario name>, made absolute, for a safe name only: common/output_folder.hpp;
// it must exist when the swarm starts). A scenario given as a file is bind-mounted read-only
// into the sim. The sim runs as --user (default: the caller's uid:gid unless that is root,
// else the image's user swarm, 10001), so its outputs belong to the caller; the agents run
// as the image's user.
// Stack mode (--stack; docs/docker.md "Docker Swarm mode"): a file for `docker stack deploy`
// (version "3.8", Docker 20.10): an attachable internal overlay network (encrypted unless
// --no-encrypt) whose addresses Docker assigns, so every process gets --dds-interface <the
// subnet> (its one address inside it) and --dds-peer <service name> for every other
// service, resolved by the process itself (middleware/peer_resolution.hpp); every service
// endpoint_mode dnsrr (the name resolves to the task's own address), one replica; agents
// restart on failure (a killed agent comes back and rejoins), the sim never; placement
// constraints per service (--placement; the sim by default on a manager, where --out must
// exist); nothing is published to the host's ports.
// Hardening (docs/docker.md "Container hardening"): every service has cap_drop [ALL],
// security_opt [no-new-privileges:true], read_only: true and a small tmpfs on /tmp; the
// sim's /out is the only writable bind mount. Every value is a double-quoted YAML scalar
// with '$' written as "$$", so Compose's variable substitution changes nothing.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/scenario.hpp"

namespace swarm::cli {

/// Bad options of `swarm compose` (a bad scenario is a swarm::ScenarioError).
class ComposeError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct ComposeOptions {
  std::string scenario;                  ///< file or builtin name; empty = kDefaultScenario
  std::vector<std::string> sets;         ///< --set key=value, checked here and forwarded to the sim
  std::string out_dir;                   ///< host folder for /out; empty = out/<scenario name>
  std::string image = "dds-swarm:latest";
  std::string subnet = "10.210.0.0/24";  ///< IPv4 CIDR, prefix 8..29
  int domain = 0;                        ///< DDS domain, 0..231
  std::string mode = "lockstep";         ///< lockstep | realtime
  std::int64_t every = 1;                ///< trajectory every K-th tick
  double join_timeout_s = 0.0;           ///< > 0: --join-timeout for every process
  double max_rate = 0.0;                 ///< > 0: the sim's --max-rate [ticks/s] (lockstep only)
  std::string user;                      ///< "UID:GID" for the sim; empty = see above
  std::string external_network;          ///< explicit: use this existing network, not an internal one
  std::string network_name = "swarm";    ///< the network's key in the file
  bool stack = false;                    ///< a `docker stack deploy` file (see above)
  bool encrypt = true;                   ///< stack: the overlay network encrypted (IPsec)
  /// stack: "SERVICE=CONSTRAINT" (SERVICE: sim, agents or uav-<id>; CONSTRAINT: a Swarm
  /// placement constraint "KEY==VALUE" or "KEY!=VALUE"); repeatable, ANDed per service.
  std::vector<std::string> placements;
  /// --run-id for the sim and every agent (hex, 1-16 digits, not 0): the agents join only that
  /// run's sim (docs/trust.md). Empty: a fresh random one per generated file.
  std::string run_id;
};

/// Restart policy of every agent service in stack mode.
inline constexpr int kStackRestartMaxAttempts = 5;
inline constexpr const char* kStackRestartDelay = "1s";

/// One service of the generated file.
struct ComposeService {
  std::string name;                  ///< "sim" or "uav-<id>"
  int uav_id = -1;                   ///< -1 for the sim
  std::string address;               ///< its IPv4 address on the compose network; stack: empty
  std::vector<std::string> command;  ///< argv
  std::vector<std::string> constraints;  ///< stack: placement constraints
};

struct ComposePlan {
  std::string subnet;   ///< normalised CIDR
  std::string gateway;  ///< first host address
  std::vector<ComposeService> services;  ///< sim first, then the agents in id order
  std::string out_dir;                   ///< absolute host folder
  std::string scenario_host_path;        ///< absolute file path, empty for a builtin
  std::string run_id;                    ///< the run id every service gets (--run-id)
};

/// The services, addresses and commands for `scenario` (already loaded with `options.sets`).
/// `scenario_file` is the scenario argument if it names an existing file, else empty.
/// Throws ComposeError on bad options (subnet syntax or too small for the swarm, domain,
/// mode, every, image, user, names, a bind mount outside the output folder, a placement
/// naming no service or with a malformed constraint, stack-only options without --stack, a
/// malformed run id) and
/// ScenarioError (key `name`) when there is no --out and the scenario's name is not safe.
ComposePlan plan_compose(const Scenario& scenario, const ComposeOptions& options,
                         const std::string& scenario_file);

/// The YAML text of `plan` (deterministic: the same input gives the same bytes). Throws
/// ComposeError if the plan's writable bind mount is not inside the output folder of
/// `options` (--out, else <cwd>/out) or its scenario path is not a regular file.
std::string render_compose(const ComposePlan& plan, const ComposeOptions& options);

/// `swarm compose`: loads the scenario, plans and renders; writes the YAML to `output_file`
/// (atomically) or, when that is empty, to stdout. Exit 0, or 2 with a message naming what
/// is wrong (nothing is written then).
int compose_command(const ComposeOptions& options, const std::string& output_file);

}  // namespace swarm::cli
