#include "tools/swarm/compose.hpp"

#include <arpa/inet.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <system_error>

#include "common/output_folder.hpp"
#include "common/scenario_yaml.hpp"
#include "middleware/run_id.hpp"
#include "middleware/transport_options.hpp"
#include "tools/swarm/commands.hpp"

namespace swarm::cli {
namespace fs = std::filesystem;
namespace {

constexpr int kMaxDomain = static_cast<int>(middleware::kMaxDomainId);
constexpr const char* kOutInContainer = "/out";
constexpr const char* kScenarioDirInContainer = "/scenario";
// The one tmpfs of every container (the root file system is read-only). Fast DDS needs no
// writable path here: UDPv4 only between containers (no SHM), and Docker's private /dev/shm
// stays writable under read_only anyway.
constexpr const char* kTmpfs = "/tmp:rw,noexec,nosuid,nodev,size=16m";
// Stack mode: /tmp as a tmpfs mount (Docker mounts it rw,nosuid,nodev,noexec), 16 MiB.
constexpr std::uint64_t kTmpfsBytes = 16u << 20;
// Stack mode: addresses kept free in the subnet for the nodes' load balancers and for tasks
// restarted before their predecessor's address is released.
constexpr std::uint64_t kStackSpareAddresses = 8;

std::string shortest(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string ipv4_string(std::uint32_t host_order) {
  in_addr a{};
  a.s_addr = htonl(host_order);
  char buf[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &a, buf, sizeof buf);
  return buf;
}

bool parse_uint(std::string_view s, std::uint32_t& out) {
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

/// "10.210.0.0/24" -> (network address, prefix). Throws ComposeError.
std::pair<std::uint32_t, int> parse_subnet(const std::string& cidr) {
  const auto slash = cidr.find('/');
  std::uint32_t prefix = 0;
  in_addr a{};
  if (slash == std::string::npos || inet_pton(AF_INET, cidr.substr(0, slash).c_str(), &a) != 1 ||
      !parse_uint(std::string_view(cidr).substr(slash + 1), prefix)) {
    throw ComposeError("--subnet '" + cidr + "' is not an IPv4 subnet in CIDR form (e.g. 10.210.0.0/24)");
  }
  if (prefix < 8 || prefix > 29) {
    throw ComposeError("--subnet '" + cidr + "': prefix length " + std::to_string(prefix) +
                       " out of range 8..29");
  }
  const std::uint32_t addr = ntohl(a.s_addr);
  const std::uint32_t mask = prefix == 0 ? 0 : ~std::uint32_t{0} << (32 - prefix);
  if ((addr & ~mask) != 0) {
    throw ComposeError("--subnet '" + cidr + "' has host bits set (did you mean " +
                       ipv4_string(addr & mask) + "/" + std::to_string(prefix) + "?)");
  }
  const std::uint32_t first = addr >> 24;
  if (first == 0 || first == 127 || first >= 224) {
    throw ComposeError("--subnet '" + cidr + "' is not a unicast network (0/8, 127/8, multicast "
                       "and reserved ranges are refused)");
  }
  return {addr, static_cast<int>(prefix)};
}

bool valid_name(const std::string& s) {
  if (s.empty() || s.size() > 63 || !std::isalnum(static_cast<unsigned char>(s[0]))) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-';
  });
}

bool has_control_or_space(const std::string& s) {
  return std::any_of(s.begin(), s.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return u < 0x20 || u == 0x7f || c == ' ';
  });
}

bool has_control(const std::string& s) {
  return std::any_of(s.begin(), s.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return u < 0x20 || u == 0x7f;
  });
}

/// UID or UID:GID, numeric.
bool valid_user(const std::string& s) {
  const auto colon = s.find(':');
  std::uint32_t v = 0;
  if (colon == std::string::npos) return parse_uint(s, v);
  return parse_uint(std::string_view(s).substr(0, colon), v) &&
         parse_uint(std::string_view(s).substr(colon + 1), v);
}

/// A YAML double-quoted scalar (JSON string syntax is valid YAML) with every '$' doubled:
/// Compose substitutes ${VAR} / $VAR in values and reads "$$" as one literal '$'.
std::string q(const std::string& s) {
  std::string doubled;
  for (const char c : s) doubled += c == '$' ? std::string("$$") : std::string(1, c);
  return yaml_quoted(doubled);
}

/// The DDS options of the process at `self`: its own interface, every other container as a
/// unicast peer, one participant per container (one probed port per peer).
std::vector<std::string> transport_args(const std::string& self,
                                        const std::vector<std::string>& addresses, int domain) {
  middleware::TransportOptions t;
  t.domain_id = static_cast<std::uint32_t>(domain);
  t.mode = middleware::TransportMode::kInterface;
  t.interface_address = self;
  t.max_participants_per_host = 1;
  for (const std::string& other : addresses) {
    if (other != self) t.peers.push_back(other);
  }
  return t.to_args();
}

/// Stack mode: Docker assigns the addresses, so the process takes its one address inside
/// `subnet` and every other service as a peer by name (resolved by the process itself).
std::vector<std::string> stack_transport_args(const std::string& self, const std::vector<std::string>& names,
                                              const std::string& subnet, int domain) {
  middleware::TransportOptions t;
  t.domain_id = static_cast<std::uint32_t>(domain);
  t.mode = middleware::TransportMode::kInterface;
  t.interface_address = subnet;
  t.max_participants_per_host = 1;
  for (const std::string& other : names) {
    if (other != self) t.peers.push_back(other);
  }
  return t.to_args();
}

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

/// "KEY==VALUE" / "KEY!=VALUE" (Swarm placement constraint syntax), normalised to
/// "KEY == VALUE"; throws ComposeError naming `what`.
std::string parse_constraint(const std::string& text, const std::string& what) {
  std::size_t op = text.find("==");
  if (const std::size_t ne = text.find("!="); ne != std::string::npos && (op == std::string::npos || ne < op)) op = ne;
  const std::string key = op == std::string::npos ? std::string() : trimmed(text.substr(0, op));
  const std::string value = op == std::string::npos ? std::string() : trimmed(text.substr(op + 2));
  const bool key_ok = !key.empty() && std::all_of(key.begin(), key.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-';
  });
  if (!key_ok || value.empty() || has_control_or_space(value) ||
      value.find_first_of("=!\"'") != std::string::npos) {
    throw ComposeError(what + ": '" + text + "' is not a placement constraint (KEY==VALUE or "
                       "KEY!=VALUE, e.g. node.hostname==host-b or node.labels.dds-swarm.uavs==true)");
  }
  return key + " " + text.substr(op, 2) + " " + value;
}

/// The --placement options by service name ("sim", "uav-<id>"); "agents" applies to every agent.
std::map<std::string, std::vector<std::string>> parse_placements(const std::vector<std::string>& placements,
                                                                 const std::vector<int>& ids) {
  std::map<std::string, std::vector<std::string>> by_service;
  for (const std::string& p : placements) {
    const auto eq = p.find('=');
    const std::string service = eq == std::string::npos ? p : trimmed(p.substr(0, eq));
    const std::string what = "--placement '" + p + "'";
    bool known = service == "sim" || service == "agents";
    for (const int id : ids) known = known || service == "uav-" + std::to_string(id);
    if (eq == std::string::npos || !known) {
      throw ComposeError(what + ": must be SERVICE=CONSTRAINT with SERVICE sim, agents or uav-<id> of "
                         "the scenario");
    }
    by_service[service].push_back(parse_constraint(p.substr(eq + 1), what));
  }
  return by_service;
}

/// `folder` absolute and lexically normal, without a trailing '/'.
std::string absolute_folder(const fs::path& folder) {
  std::string s = fs::absolute(folder).lexically_normal().string();
  if (s.size() > 1 && s.back() == '/') s.pop_back();
  return s;
}

/// True if `path` is `folder` or lies inside it (both absolute and lexically normal).
bool within(const fs::path& path, const fs::path& folder) {
  const auto rel = path.lexically_relative(folder);
  return !rel.empty() && *rel.begin() != "..";
}

/// The bind mounts of a plan: the output folder (read-write, the only writable mount) and
/// the scenario file (read-only). Refuses (ComposeError) a writable bind outside the output
/// folder the options chose (--out, else <cwd>/out) and a read-only bind that is not a
/// regular file.
void check_binds(const ComposePlan& plan, const ComposeOptions& o) {
  const fs::path root = absolute_folder(o.out_dir.empty() ? fs::path("out") : fs::path(o.out_dir));
  if (plan.out_dir.empty() || !within(plan.out_dir, root)) {
    throw ComposeError("the writable bind mount '" + plan.out_dir + "' is outside the output folder " +
                       root.string() + " (use --out DIR)");
  }
  std::error_code ec;
  if (!plan.scenario_host_path.empty() && !fs::is_regular_file(plan.scenario_host_path, ec)) {
    throw ComposeError("the scenario '" + plan.scenario_host_path +
                       "' is not a regular file (it is bind-mounted read-only)");
  }
}

}  // namespace

namespace {

void check_options(const ComposeOptions& o) {
  if (o.domain < 0 || o.domain > kMaxDomain) {
    throw ComposeError("--domain " + std::to_string(o.domain) + " out of range 0.." +
                       std::to_string(kMaxDomain));
  }
  if (o.mode != "lockstep" && o.mode != "realtime") {
    throw ComposeError("--mode '" + o.mode + "': must be lockstep or realtime");
  }
  if (o.every < 1) throw ComposeError("--every " + std::to_string(o.every) + ": must be >= 1");
  if (o.join_timeout_s < 0) throw ComposeError("--join-timeout must be positive");
  if (o.max_rate < 0) throw ComposeError("--max-rate must be positive");
  if (o.max_rate > 0 && o.mode != "lockstep") {
    throw ComposeError("--max-rate is a lockstep option (realtime runs at 1 / dt)");
  }
  if (o.image.empty() || has_control_or_space(o.image)) {
    throw ComposeError("--image '" + o.image + "' is not an image name");
  }
  if (!o.user.empty() && !valid_user(o.user)) {
    throw ComposeError("--user '" + o.user + "': must be UID or UID:GID (numbers)");
  }
  if (!valid_name(o.network_name)) {
    throw ComposeError("network name '" + o.network_name + "' is not a valid name");
  }
  if (!o.external_network.empty() && !valid_name(o.external_network)) {
    throw ComposeError("--external-network '" + o.external_network + "' is not a valid network name");
  }
  if (!o.stack && (!o.placements.empty() || !o.encrypt)) {
    throw ComposeError("--placement and --no-encrypt are options of --stack (Docker Swarm mode)");
  }
  if (!o.run_id.empty() && !middleware::parse_run_id(o.run_id)) {
    throw ComposeError("--run-id '" + o.run_id + "': must be 1-16 hex digits, not 0");
  }
}

/// The sim's command up to its transport options.
std::vector<std::string> sim_command(const ComposeOptions& o, const std::string& scenario_arg,
                                     const std::string& run_id) {
  std::vector<std::string> c = {"swarm-sim", scenario_arg, "--run-id", run_id};
  for (const std::string& s : o.sets) c.insert(c.end(), {"--set", s});
  c.insert(c.end(), {"--out", kOutInContainer, "--every", std::to_string(o.every), "--mode", o.mode});
  if (o.join_timeout_s > 0) c.insert(c.end(), {"--join-timeout", shortest(o.join_timeout_s)});
  if (o.max_rate > 0) c.insert(c.end(), {"--max-rate", shortest(o.max_rate)});
  return c;
}

/// Adds the sim and one service per id (sorted) to `plan`: fixed addresses on the compose
/// network, or (stack) names and placement constraints.
void add_services(ComposePlan& plan, const ComposeOptions& o, const std::vector<int>& ids,
                  std::uint32_t network, const std::string& scenario_arg) {
  std::vector<std::string> peers;  // addresses, or (stack) service names; the sim first
  peers.push_back(o.stack ? std::string("sim") : ipv4_string(network + 2));
  for (std::size_t i = 0; i < ids.size(); ++i) {
    peers.push_back(o.stack ? "uav-" + std::to_string(ids[i])
                            : ipv4_string(network + 3 + static_cast<std::uint32_t>(i)));
  }
  const auto placements = o.stack ? parse_placements(o.placements, ids)
                                  : std::map<std::string, std::vector<std::string>>{};
  const auto constraints_of = [&placements](const std::string& service, bool agent) {
    std::vector<std::string> c;
    const auto add = [&](const std::string& key) {
      if (const auto it = placements.find(key); it != placements.end()) {
        c.insert(c.end(), it->second.begin(), it->second.end());
      }
    };
    if (agent) add("agents");
    add(service);
    return c;
  };
  const auto transport = [&](std::size_t i) {
    return o.stack ? stack_transport_args(peers[i], peers, plan.subnet, o.domain)
                   : transport_args(peers[i], peers, o.domain);
  };
  for (std::size_t i = 0; i <= ids.size(); ++i) {
    ComposeService s;
    s.uav_id = i == 0 ? -1 : ids[i - 1];
    s.name = i == 0 ? std::string("sim") : "uav-" + std::to_string(s.uav_id);
    s.address = o.stack ? std::string() : peers[i];
    if (i == 0) {
      s.command = sim_command(o, scenario_arg, plan.run_id);
    } else {
      s.command = {"swarm-agent", "--id", std::to_string(s.uav_id), "--run-id", plan.run_id};
      if (o.join_timeout_s > 0) s.command.insert(s.command.end(), {"--join-timeout", shortest(o.join_timeout_s)});
    }
    const auto t = transport(i);
    s.command.insert(s.command.end(), t.begin(), t.end());
    if (o.stack) {
      s.constraints = constraints_of(s.name, i != 0);
      // The sim writes --out on its node: by default a manager (where one deploys).
      if (i == 0 && s.constraints.empty()) s.constraints.push_back("node.role == manager");
    }
    plan.services.push_back(std::move(s));
  }
}

}  // namespace

ComposePlan plan_compose(const Scenario& scenario, const ComposeOptions& o,
                         const std::string& scenario_file) {
  check_options(o);
  if (scenario.uavs.empty()) {
    throw ComposeError(scenario.source + ": the scenario has no UAVs");
  }

  ComposePlan plan;
  const auto [network, prefix] = parse_subnet(o.subnet);
  plan.subnet = ipv4_string(network) + "/" + std::to_string(prefix);
  const std::uint64_t hosts = (std::uint64_t{1} << (32 - prefix)) - 2;  // minus network, broadcast
  // Gateway, sim, agents; a stack also needs one load-balancer address per node and free
  // addresses for restarted tasks (kStackSpareAddresses).
  const std::uint64_t needed = 2 + scenario.uavs.size() + (o.stack ? kStackSpareAddresses : 0);
  if (needed > hosts) {
    throw ComposeError("--subnet " + plan.subnet + " has " + std::to_string(hosts) +
                       " host addresses; the gateway, the sim and " +
                       std::to_string(scenario.uavs.size()) + " agents need " +
                       std::to_string(needed) +
                       (o.stack ? " with " + std::to_string(kStackSpareAddresses) +
                                      " spare ones for nodes and restarted tasks"
                                : std::string()) +
                       " (use a shorter prefix)");
  }
  plan.gateway = ipv4_string(network + 1);

  std::vector<int> ids;
  for (const UavSpec& u : scenario.uavs) ids.push_back(u.id);
  std::sort(ids.begin(), ids.end());

  plan.out_dir = absolute_folder(o.out_dir.empty() ? default_output_folder(scenario) : fs::path(o.out_dir));
  if (has_control(plan.out_dir)) throw ComposeError("--out '" + o.out_dir + "' has control characters");
  if (plan.out_dir == "/") throw ComposeError("--out may not be /");

  std::string scenario_arg = scenario.name;  // a builtin: its name
  if (!scenario_file.empty()) {
    const fs::path file = fs::absolute(scenario_file).lexically_normal();
    if (has_control(file.string())) throw ComposeError("scenario path has control characters");
    plan.scenario_host_path = file.string();
    scenario_arg = std::string(kScenarioDirInContainer) + "/" + file.filename().string();
  }
  check_binds(plan, o);
  plan.run_id = o.run_id.empty() ? middleware::random_run_id() : o.run_id;
  add_services(plan, o, ids, network, scenario_arg);
  return plan;
}

namespace {

/// `command: [...]`, a flow sequence wrapped at about 100 columns (the continuation lines
/// are indented deeper than the key, as YAML requires).
void write_command(std::ostream& y, const std::vector<std::string>& command) {
  y << "    command: [";
  std::size_t column = 14;
  for (std::size_t i = 0; i < command.size(); ++i) {
    const std::string item = q(command[i]) + (i + 1 < command.size() ? "," : "]");
    if (i > 0 && column + 1 + item.size() > 100) {
      y << "\n              ";
      column = 14;
    } else if (i > 0) {
      y << ' ';
      ++column;
    }
    y << item;
    column += item.size();
  }
  y << "\n";
}

/// The sim's user: --user, else the caller's uid:gid unless root (then the image's user).
void write_sim_user(std::ostream& y, const ComposeOptions& o) {
  if (!o.user.empty()) {
    y << "    user: " << q(o.user) << "\n";
  } else if (const uid_t uid = ::getuid(); uid != 0) {
    y << "    user: " << q(std::to_string(uid) + ":" + std::to_string(::getgid())) << "\n";
  }
}

/// The sim's bind mounts (list items of `volumes:`): /out, and the scenario file read-only.
void write_sim_binds(std::ostream& y, const ComposePlan& plan) {
  y << "      - type: bind\n";
  y << "        source: " << q(plan.out_dir) << "\n";
  y << "        target: " << q(kOutInContainer) << "\n";
  if (!plan.scenario_host_path.empty()) {
    y << "      - type: bind\n";
    y << "        source: " << q(plan.scenario_host_path) << "\n";
    y << "        target: "
      << q(std::string(kScenarioDirInContainer) + "/" + fs::path(plan.scenario_host_path).filename().string())
      << "\n";
    y << "        read_only: true\n";
  }
}

void write_labels(std::ostream& y, const ComposeService& s, const char* indent) {
  y << indent << "labels:\n";
  y << indent << "  org.dds-swarm.role: " << q(s.uav_id < 0 ? "sim" : "agent") << "\n";
  if (s.uav_id >= 0) y << indent << "  org.dds-swarm.uav-id: " << q(std::to_string(s.uav_id)) << "\n";
}

std::string render_plain(const ComposePlan& plan, const ComposeOptions& o) {
  const std::size_t agents = plan.services.size() - 1;
  std::ostringstream y;
  y << "# dds-swarm compose file, generated by `swarm compose` (do not edit; regenerate).\n"
    << "# 1 sim + " << agents << " agent" << (agents == 1 ? "" : "s") << ", one container each, on "
    << (o.external_network.empty() ? "an internal network " + plan.subnet
                                   : "the EXISTING network " + o.external_network + " (" + plan.subnet + ")")
    << ";\n"
    << "# DDS: UDPv4 on each container's own address, static unicast peers (no multicast, no SHM).\n"
    << "# Run id " << plan.run_id << ": the agents join only this run's sim (regenerate for a new id).\n"
    << "# Every container: cap_drop ALL, no-new-privileges, read-only root, tmpfs /tmp.\n"
    << "# Outputs: " << plan.out_dir << " (create it first). Run:\n"
    << "#   docker-compose -p NAME -f THIS_FILE up -d   # or: docker compose ...\n"
    << "#   docker wait NAME_sim_1                      # (compose v2: NAME-sim-1)\n"
    << "#   docker-compose -p NAME -f THIS_FILE down -v --remove-orphans\n";
  y << "services:\n";
  for (const ComposeService& s : plan.services) {
    y << "  " << s.name << ":\n";
    y << "    image: " << q(o.image) << "\n";
    y << "    init: true\n";
    y << "    restart: \"no\"\n";
    y << "    stop_grace_period: 10s\n";
    // Hardening (docs/docker.md "Container hardening"): no capabilities, no privilege gain
    // through setuid/file capabilities, a read-only root file system; /out (the sim's bind
    // mount) and a small /tmp are the only writable places.
    y << "    cap_drop: [\"ALL\"]\n";
    y << "    security_opt: [\"no-new-privileges:true\"]\n";
    y << "    read_only: true\n";
    y << "    tmpfs: [" << q(kTmpfs) << "]\n";
    if (s.uav_id < 0) write_sim_user(y, o);
    write_labels(y, s, "    ");
    write_command(y, s.command);
    if (s.uav_id < 0) {
      y << "    volumes:\n";
      write_sim_binds(y, plan);
    }
    y << "    networks:\n";
    y << "      " << o.network_name << ":\n";
    y << "        ipv4_address: " << q(s.address) << "\n";
  }
  y << "networks:\n";
  y << "  " << o.network_name << ":\n";
  if (o.external_network.empty()) {
    y << "    driver: bridge\n";
    y << "    internal: true\n";
    y << "    ipam:\n";
    y << "      config:\n";
    y << "        - subnet: " << q(plan.subnet) << "\n";
    y << "          gateway: " << q(plan.gateway) << "\n";
  } else {
    y << "    external: true\n";
    y << "    name: " << q(o.external_network) << "\n";
  }
  return y.str();
}

/// The `deploy:` section of a stack service.
void write_deploy(std::ostream& y, const ComposeService& s) {
  y << "    deploy:\n";
  y << "      mode: replicated\n";
  y << "      replicas: 1\n";
  // The service name resolves to its task's own address (no virtual IP, no load balancer).
  y << "      endpoint_mode: dnsrr\n";
  y << "      restart_policy:\n";
  if (s.uav_id < 0) {
    y << "        condition: none\n";
  } else {  // a crashed or killed agent comes back and rejoins (docs/faults.md)
    y << "        condition: on-failure\n";
    y << "        delay: " << kStackRestartDelay << "\n";
    y << "        max_attempts: " << kStackRestartMaxAttempts << "\n";
  }
  if (!s.constraints.empty()) {
    y << "      placement:\n";
    y << "        constraints:\n";
    for (const std::string& c : s.constraints) y << "          - " << q(c) << "\n";
  }
  write_labels(y, s, "      ");
}

std::string render_stack(const ComposePlan& plan, const ComposeOptions& o) {
  const std::size_t agents = plan.services.size() - 1;
  std::ostringstream y;
  y << "# dds-swarm stack file, generated by `swarm compose --stack` (do not edit; regenerate).\n"
    << "# 1 sim + " << agents << " agent service" << (agents == 1 ? "" : "s") << " on "
    << (o.external_network.empty()
            ? std::string("an attachable internal overlay network ") + plan.subnet +
                  (o.encrypt ? " (encrypted)" : " (not encrypted)")
            : "the EXISTING network " + o.external_network + " (" + plan.subnet + ")")
    << "; nothing published.\n"
    << "# DDS: UDPv4 on each task's address in the subnet, peers by service name (no multicast).\n"
    << "# Run id " << plan.run_id << ": the agents (restarted ones too) join only this run's sim.\n"
    << "# Every container: cap_drop ALL, read-only root, tmpfs /tmp. Agents restart on failure.\n"
    << "# Outputs: " << plan.out_dir << " on the sim's node (create it there first). Run:\n"
    << "#   docker stack deploy --resolve-image never -c THIS_FILE NAME\n"
    << "#   docker service logs NAME_sim                # progress, joins, losses\n"
    << "#   docker stack rm NAME\n";
  y << "version: \"3.8\"\n";
  y << "services:\n";
  for (const ComposeService& s : plan.services) {
    y << "  " << s.name << ":\n";
    y << "    image: " << q(o.image) << "\n";
    y << "    init: true\n";
    y << "    stop_grace_period: 10s\n";
    // Hardening: as the compose file's, except no-new-privileges, which `docker stack
    // deploy` (20.10) ignores; the image has no setuid/setgid file and no capability is left.
    y << "    cap_drop: [\"ALL\"]\n";
    y << "    read_only: true\n";
    if (s.uav_id < 0) write_sim_user(y, o);
    write_labels(y, s, "    ");
    write_command(y, s.command);
    y << "    volumes:\n";
    y << "      - type: tmpfs\n";
    y << "        target: \"/tmp\"\n";
    y << "        tmpfs:\n";
    y << "          size: " << kTmpfsBytes << "\n";
    if (s.uav_id < 0) write_sim_binds(y, plan);
    y << "    networks: [" << o.network_name << "]\n";
    write_deploy(y, s);
  }
  y << "networks:\n";
  y << "  " << o.network_name << ":\n";
  if (o.external_network.empty()) {
    y << "    driver: overlay\n";
    y << "    attachable: true\n";
    y << "    internal: true\n";
    if (o.encrypt) {  // IPsec between nodes (docs/docker.md "Encryption")
      y << "    driver_opts:\n";
      y << "      encrypted: \"\"\n";
    }
    y << "    ipam:\n";
    y << "      config:\n";
    y << "        - subnet: " << q(plan.subnet) << "\n";
  } else {
    y << "    external: true\n";
    y << "    name: " << q(o.external_network) << "\n";
  }
  return y.str();
}

}  // namespace

std::string render_compose(const ComposePlan& plan, const ComposeOptions& o) {
  check_binds(plan, o);
  return o.stack ? render_stack(plan, o) : render_plain(plan, o);
}

int compose_command(const ComposeOptions& options, const std::string& output_file) {
  std::string text;
  try {
    const std::string arg = options.scenario.empty() ? std::string(kDefaultScenario) : options.scenario;
    std::vector<ParamOverride> sets;
    for (const std::string& s : options.sets) sets.push_back(parse_override(s));
    const Scenario scenario = load_scenario(arg, sets);
    require_wire_limits(scenario);
    std::error_code ec;
    const bool is_file = fs::is_regular_file(arg, ec);
    const ComposePlan plan = plan_compose(scenario, options, is_file ? arg : std::string());
    text = render_compose(plan, options);
    if (!fs::is_directory(plan.out_dir, ec)) {
      std::cerr << "note: create " << plan.out_dir << " before `up` (the sim writes its outputs there)\n";
    }
  } catch (const ScenarioError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const ComposeError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  }
  if (output_file.empty()) {
    std::cout << text << std::flush;
    if (!std::cout) {
      std::cerr << "error: cannot write the compose file to stdout\n";
      return kExitFailure;
    }
    return kExitOk;
  }
  const fs::path target(output_file);
  const fs::path tmp = target.string() + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f << text;
    f.close();
    if (!f) {
      std::error_code ec;
      fs::remove(tmp, ec);
      std::cerr << "error: cannot write " << tmp.string() << "\n";
      return kExitFailure;
    }
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    std::cerr << "error: cannot write " << target.string() << ": " << ec.message() << "\n";
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace swarm::cli
