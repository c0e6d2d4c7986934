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
#include <sstream>
#include <system_error>

#include "common/output_folder.hpp"
#include "common/scenario_yaml.hpp"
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

ComposePlan plan_compose(const Scenario& scenario, const ComposeOptions& o,
                         const std::string& scenario_file) {
  if (o.domain < 0 || o.domain > kMaxDomain) {
    throw ComposeError("--domain " + std::to_string(o.domain) + " out of range 0.." +
                       std::to_string(kMaxDomain));
  }
  if (o.mode != "lockstep" && o.mode != "realtime") {
    throw ComposeError("--mode '" + o.mode + "': must be lockstep or realtime");
  }
  if (o.every < 1) throw ComposeError("--every " + std::to_string(o.every) + ": must be >= 1");
  if (o.join_timeout_s < 0) throw ComposeError("--join-timeout must be positive");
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
  if (scenario.uavs.empty()) {
    throw ComposeError(scenario.source + ": the scenario has no UAVs");
  }

  ComposePlan plan;
  const auto [network, prefix] = parse_subnet(o.subnet);
  plan.subnet = ipv4_string(network) + "/" + std::to_string(prefix);
  const std::uint64_t hosts = (std::uint64_t{1} << (32 - prefix)) - 2;  // minus network, broadcast
  const std::uint64_t needed = 2 + scenario.uavs.size();               // gateway, sim, agents
  if (needed > hosts) {
    throw ComposeError("--subnet " + plan.subnet + " has " + std::to_string(hosts) +
                       " host addresses; the gateway, the sim and " +
                       std::to_string(scenario.uavs.size()) + " agents need " +
                       std::to_string(needed) + " (use a shorter prefix)");
  }
  plan.gateway = ipv4_string(network + 1);

  std::vector<int> ids;
  for (const UavSpec& u : scenario.uavs) ids.push_back(u.id);
  std::sort(ids.begin(), ids.end());
  std::vector<std::string> addresses;
  addresses.push_back(ipv4_string(network + 2));
  for (std::size_t i = 0; i < ids.size(); ++i) {
    addresses.push_back(ipv4_string(network + 3 + static_cast<std::uint32_t>(i)));
  }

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

  ComposeService sim;
  sim.name = "sim";
  sim.address = addresses[0];
  sim.command = {"swarm-sim", scenario_arg};
  for (const std::string& s : o.sets) {
    sim.command.push_back("--set");
    sim.command.push_back(s);
  }
  sim.command.insert(sim.command.end(), {"--out", kOutInContainer, "--every", std::to_string(o.every),
                                         "--mode", o.mode});
  if (o.join_timeout_s > 0) {
    sim.command.push_back("--join-timeout");
    sim.command.push_back(shortest(o.join_timeout_s));
  }
  const auto sim_transport = transport_args(sim.address, addresses, o.domain);
  sim.command.insert(sim.command.end(), sim_transport.begin(), sim_transport.end());
  plan.services.push_back(std::move(sim));

  for (std::size_t i = 0; i < ids.size(); ++i) {
    ComposeService agent;
    agent.uav_id = ids[i];
    agent.name = "uav-" + std::to_string(ids[i]);
    agent.address = addresses[i + 1];
    agent.command = {"swarm-agent", "--id", std::to_string(ids[i])};
    if (o.join_timeout_s > 0) {
      agent.command.push_back("--join-timeout");
      agent.command.push_back(shortest(o.join_timeout_s));
    }
    const auto t = transport_args(agent.address, addresses, o.domain);
    agent.command.insert(agent.command.end(), t.begin(), t.end());
    plan.services.push_back(std::move(agent));
  }
  return plan;
}

std::string render_compose(const ComposePlan& plan, const ComposeOptions& o) {
  check_binds(plan, o);
  const std::size_t agents = plan.services.size() - 1;
  std::ostringstream y;
  y << "# dds-swarm compose file, generated by `swarm compose` (do not edit; regenerate).\n"
    << "# 1 sim + " << agents << " agent" << (agents == 1 ? "" : "s") << ", one container each, on "
    << (o.external_network.empty() ? "an internal network " + plan.subnet
                                   : "the EXISTING network " + o.external_network + " (" + plan.subnet + ")")
    << ";\n"
    << "# DDS: UDPv4 on each container's own address, static unicast peers (no multicast, no SHM).\n"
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
    if (s.uav_id < 0) {
      if (!o.user.empty()) {
        y << "    user: " << q(o.user) << "\n";
      } else if (const uid_t uid = ::getuid(); uid != 0) {
        y << "    user: " << q(std::to_string(uid) + ":" + std::to_string(::getgid())) << "\n";
      }
    }
    y << "    labels:\n";
    y << "      org.dds-swarm.role: " << q(s.uav_id < 0 ? "sim" : "agent") << "\n";
    if (s.uav_id >= 0) y << "      org.dds-swarm.uav-id: " << q(std::to_string(s.uav_id)) << "\n";
    // A flow sequence, wrapped at about 100 columns (the continuation lines are indented
    // deeper than the key, as YAML requires).
    y << "    command: [";
    std::size_t column = 14;
    for (std::size_t i = 0; i < s.command.size(); ++i) {
      const std::string item = q(s.command[i]) + (i + 1 < s.command.size() ? "," : "]");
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
    if (s.uav_id < 0) {
      y << "    volumes:\n";
      y << "      - type: bind\n";
      y << "        source: " << q(plan.out_dir) << "\n";
      y << "        target: " << q(kOutInContainer) << "\n";
      if (!plan.scenario_host_path.empty()) {
        y << "      - type: bind\n";
        y << "        source: " << q(plan.scenario_host_path) << "\n";
        y << "        target: "
          << q(std::string(kScenarioDirInContainer) + "/" +
               fs::path(plan.scenario_host_path).filename().string())
          << "\n";
        y << "        read_only: true\n";
      }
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

int compose_command(const ComposeOptions& options, const std::string& output_file) {
  std::string text;
  try {
    const std::string arg = options.scenario.empty() ? std::string(kDefaultScenario) : options.scenario;
    std::vector<ParamOverride> sets;
    for (const std::string& s : options.sets) sets.push_back(parse_override(s));
    const Scenario scenario = load_scenario(arg, sets);
    require_distributed_support(scenario);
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
