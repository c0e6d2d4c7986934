#include "middleware/peer_resolution.hpp"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <netdb.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <thread>

namespace swarm::middleware {

namespace {

bool is_ipv4_literal(const std::string& s) {
  in_addr a{};
  return inet_pton(AF_INET, s.c_str(), &a) == 1;
}

std::uint32_t ipv4_host_order(const std::string& s) {
  in_addr a{};
  inet_pton(AF_INET, s.c_str(), &a);
  return ntohl(a.s_addr);
}

std::string join(const std::vector<std::string>& v, std::string_view sep) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) out += (i == 0 ? "" : std::string(sep)) + v[i];
  return out;
}

std::string seconds_text(double s) {
  std::string t = std::to_string(s);
  t.erase(t.find_last_not_of('0') + 1);
  if (!t.empty() && t.back() == '.') t.pop_back();
  return t;
}

/// The local addresses inside the --dds-interface subnet `cidr`.
std::vector<std::string> addresses_in(const std::string& cidr, const std::vector<std::string>& local) {
  std::uint32_t net = 0;
  int prefix = 0;
  parse_ipv4_cidr(cidr, net, prefix);
  const std::uint32_t mask = prefix == 0 ? 0u : ~std::uint32_t{0} << (32 - prefix);
  std::vector<std::string> inside;
  for (const std::string& a : local) {
    if (is_ipv4_literal(a) && (ipv4_host_order(a) & mask) == net) inside.push_back(a);
  }
  return inside;
}

/// State of one resolution: the names still open and their last errors.
struct Pending {
  std::map<std::string, std::string> last_error;  // name -> why it did not resolve yet
  std::map<std::string, std::vector<std::string>> resolved;
  bool interface_open = false;
  std::string interface_error;

  std::vector<std::string> open_names(const std::string& cidr) const {
    std::vector<std::string> names;
    if (interface_open) names.push_back("--dds-interface " + cidr);
    for (const auto& [name, why] : last_error) names.push_back(name);
    return names;
  }
};

/// One attempt at every open name; throws PeerResolutionError for a kFailed lookup or a
/// subnet with several local addresses.
void attempt(Pending& p, const TransportOptions& o, const ResolveEnv& env, std::string& iface) {
  if (p.interface_open) {
    const std::vector<std::string> local = env.interfaces();
    const std::vector<std::string> inside = addresses_in(o.interface_address, local);
    if (inside.size() > 1) {
      throw PeerResolutionError("--dds-interface " + o.interface_address + " holds " +
                                std::to_string(inside.size()) + " of this host's addresses (" +
                                join(inside, ", ") + "); give one address or a narrower subnet");
    }
    if (inside.size() == 1) {
      iface = inside.front();
      p.interface_open = false;
    } else {
      p.interface_error = "no local address inside it (this host has " +
                          (local.empty() ? std::string("none") : join(local, ", ")) + ")";
    }
  }
  for (auto it = p.last_error.begin(); it != p.last_error.end();) {
    Lookup l = env.lookup(it->first);
    if (l.status == Lookup::Status::kFailed) {
      throw PeerResolutionError("DDS peer '" + it->first + "' cannot be resolved: " + l.error);
    }
    if (l.status == Lookup::Status::kResolved && !l.addresses.empty()) {
      p.resolved[it->first] = std::move(l.addresses);
      it = p.last_error.erase(it);
    } else {
      it->second = l.error.empty() ? std::string("no IPv4 address") : l.error;
      ++it;
    }
  }
}

std::string timeout_message(const Pending& p, const TransportOptions& o, double timeout_s) {
  std::vector<std::string> why;
  if (p.interface_open) why.push_back("--dds-interface " + o.interface_address + ": " + p.interface_error);
  std::vector<std::string> names;
  for (const auto& [name, error] : p.last_error) {
    names.push_back(name);
    why.push_back(name + ": " + error);
  }
  std::string head = names.empty() ? std::string("the DDS interface subnet")
                                   : "DDS peer" + std::string(names.size() == 1 ? " " : "s ") + join(names, ", ");
  if (!names.empty() && p.interface_open) head += " and the DDS interface subnet";
  return head + " did not resolve within " + seconds_text(timeout_s) + " s (" + join(why, "; ") + ")";
}

}  // namespace

Lookup getaddrinfo_ipv4(const std::string& name) {
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* res = nullptr;
  const int rc = ::getaddrinfo(name.c_str(), nullptr, &hints, &res);
  Lookup l;
  if (rc != 0) {
    l.error = rc == EAI_SYSTEM ? std::string("system error") : std::string(gai_strerror(rc));
    const bool transient = rc == EAI_NONAME || rc == EAI_AGAIN || rc == EAI_FAIL
#ifdef EAI_NODATA
                           || rc == EAI_NODATA
#endif
#ifdef EAI_ADDRFAMILY
                           || rc == EAI_ADDRFAMILY
#endif
        ;
    l.status = transient ? Lookup::Status::kNotYet : Lookup::Status::kFailed;
    return l;
  }
  for (const addrinfo* ai = res; ai != nullptr; ai = ai->ai_next) {
    if (ai->ai_family != AF_INET) continue;
    char buf[INET_ADDRSTRLEN] = {};
    const auto* sin = reinterpret_cast<const sockaddr_in*>(ai->ai_addr);
    if (inet_ntop(AF_INET, &sin->sin_addr, buf, sizeof buf) == nullptr) continue;
    if (std::find(l.addresses.begin(), l.addresses.end(), buf) == l.addresses.end()) {
      l.addresses.emplace_back(buf);
    }
  }
  ::freeaddrinfo(res);
  l.status = l.addresses.empty() ? Lookup::Status::kNotYet : Lookup::Status::kResolved;
  if (l.addresses.empty()) l.error = "no IPv4 address";
  return l;
}

std::vector<std::string> local_ipv4_addresses() {
  std::vector<std::string> out;
  ifaddrs* list = nullptr;
  if (::getifaddrs(&list) != 0) return out;
  for (const ifaddrs* i = list; i != nullptr; i = i->ifa_next) {
    if (i->ifa_addr == nullptr || i->ifa_addr->sa_family != AF_INET || (i->ifa_flags & IFF_UP) == 0) {
      continue;
    }
    char buf[INET_ADDRSTRLEN] = {};
    const auto* sin = reinterpret_cast<const sockaddr_in*>(i->ifa_addr);
    if (inet_ntop(AF_INET, &sin->sin_addr, buf, sizeof buf) != nullptr) out.emplace_back(buf);
  }
  ::freeifaddrs(list);
  return out;
}

double RetryPolicy::delay_after(int attempt) const {
  const double d = first_delay_s * std::pow(factor, std::max(attempt, 0));
  return std::isfinite(d) ? std::min(d, max_delay_s) : max_delay_s;
}

bool has_names(const TransportOptions& o) {
  if (o.mode != TransportMode::kInterface) return false;
  if (o.interface_address.find('/') != std::string::npos) return true;
  return std::any_of(o.peers.begin(), o.peers.end(),
                     [](const std::string& p) { return !is_ipv4_literal(p); });
}

TransportOptions resolve_names(const TransportOptions& options, const RetryPolicy& policy,
                               const ResolveEnv& env) {
  validate(options);  // syntax first: a malformed name is an error now, not after the timeout
  if (!has_names(options)) return options;
  if (!(policy.first_delay_s > 0) || !(policy.factor >= 1) || !(policy.max_delay_s >= policy.first_delay_s) ||
      !(policy.timeout_s >= 0)) {
    throw TransportError("name resolution retry policy out of range");
  }
  const auto steady_now = [] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  };
  const auto now = env.now_s ? env.now_s : std::function<double()>(steady_now);
  const auto sleep = env.sleep_s ? env.sleep_s : std::function<void(double)>([](double s) {
    std::this_thread::sleep_for(std::chrono::duration<double>(s));
  });

  Pending p;
  p.interface_open = options.interface_address.find('/') != std::string::npos;
  for (const std::string& peer : options.peers) {
    if (!is_ipv4_literal(peer)) p.last_error[peer] = "not tried";
  }
  std::string iface = options.interface_address;
  const double deadline = now() + policy.timeout_s;
  for (int k = 0;; ++k) {
    attempt(p, options, env, iface);
    if (!p.interface_open && p.last_error.empty()) break;
    const double left = deadline - now();
    if (left <= 0) throw PeerResolutionError(timeout_message(p, options, policy.timeout_s));
    if (k == 0 && env.on_wait) env.on_wait(p.open_names(options.interface_address));
    sleep(std::min(policy.delay_after(k), left));
  }

  TransportOptions out = options;
  out.interface_address = iface;
  out.peers.clear();
  const auto add = [&out](const std::string& a) {
    if (std::find(out.peers.begin(), out.peers.end(), a) == out.peers.end()) out.peers.push_back(a);
  };
  for (const std::string& peer : options.peers) {
    if (is_ipv4_literal(peer)) {
      add(peer);
    } else {
      for (const std::string& a : p.resolved.at(peer)) add(a);
    }
  }
  return out;
}

}  // namespace swarm::middleware
