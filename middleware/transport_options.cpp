#include "middleware/transport_options.hpp"

#include <arpa/inet.h>

#include <algorithm>
#include <fstream>

namespace swarm::middleware {

namespace {

bool is_ipv4(const std::string& s) {
  in_addr a{};
  return inet_pton(AF_INET, s.c_str(), &a) == 1;
}

bool is_wildcard(const std::string& s) {
  return s.empty() || s == "0.0.0.0" || s == "::" || s == "*";
}

std::string join(const std::vector<std::string>& v, std::string_view sep) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i != 0) out += sep;
    out += v[i];
  }
  return out;
}

bool all_digits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

bool valid_label(std::string_view label) {
  if (label.empty() || label.size() > 63 || label.front() == '-' || label.back() == '-') {
    return false;
  }
  return std::all_of(label.begin(), label.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
           c == '-' || c == '_';
  });
}

}  // namespace

bool is_host_name(std::string_view text) {
  if (!text.empty() && text.back() == '.') text.remove_suffix(1);
  if (text.empty() || text.size() > 253) return false;
  bool numeric = true;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = text.find('.', start);
    const std::string_view label = text.substr(start, dot == std::string_view::npos ? dot : dot - start);
    if (!valid_label(label)) return false;
    numeric = numeric && all_digits(label);
    if (dot == std::string_view::npos) break;
    start = dot + 1;
  }
  return !numeric;
}

bool parse_ipv4_cidr(std::string_view text, std::uint32_t& network, int& prefix) {
  const std::size_t slash = text.find('/');
  if (slash == std::string_view::npos) return false;
  const std::string_view bits = text.substr(slash + 1);
  if (!all_digits(bits) || bits.size() > 2) return false;
  const int p = std::stoi(std::string(bits));
  in_addr a{};
  if (p > 32 || inet_pton(AF_INET, std::string(text.substr(0, slash)).c_str(), &a) != 1) return false;
  const std::uint32_t addr = ntohl(a.s_addr);
  const std::uint32_t mask = p == 0 ? 0u : ~std::uint32_t{0} << (32 - p);
  if ((addr & ~mask) != 0) return false;
  network = addr;
  prefix = p;
  return true;
}

std::string_view to_string(Discovery discovery) {
  return discovery == Discovery::kServer ? "server" : "simple";
}

Discovery parse_discovery(std::string_view text) {
  if (text == "simple") return Discovery::kSimple;
  if (text == "server") return Discovery::kServer;
  throw TransportError("DDS discovery must be 'simple' or 'server', got '" + std::string(text) +
                       "'");
}

std::uint16_t discovery_server_port(std::uint32_t domain_id) {
  return static_cast<std::uint16_t>(7400u + 250u * domain_id);
}

std::string_view to_string(TransportMode mode) {
  switch (mode) {
    case TransportMode::kLoopback:
      return "loopback";
    case TransportMode::kInterface:
      return "interface";
    case TransportMode::kXmlProfile:
      return "xml-profile";
  }
  return "?";
}

TransportMode parse_transport_mode(std::string_view text) {
  for (TransportMode m : {TransportMode::kLoopback, TransportMode::kInterface,
                          TransportMode::kXmlProfile}) {
    if (text == to_string(m)) return m;
  }
  throw TransportError("DDS transport mode must be 'loopback', 'interface' or 'xml-profile', got '" +
                       std::string(text) + "'");
}

std::vector<std::string> TransportOptions::to_args() const {
  std::vector<std::string> a = {"--domain", std::to_string(domain_id)};
  switch (mode) {
    case TransportMode::kLoopback:
      break;
    case TransportMode::kInterface:
      a.insert(a.end(), {"--dds-interface", interface_address});
      for (const std::string& p : peers) a.insert(a.end(), {"--dds-peer", p});
      break;
    case TransportMode::kXmlProfile:
      a.insert(a.end(), {"--dds-profile", profile_file});
      if (!profile_name.empty()) a.insert(a.end(), {"--dds-profile-name", profile_name});
      break;
  }
  if (shared_memory) a.emplace_back("--dds-shm");
  if (max_participants_per_host != kMaxParticipantsPerHost) {
    a.insert(a.end(), {"--dds-max-participants", std::to_string(max_participants_per_host)});
  }
  if (discovery != Discovery::kSimple) a.insert(a.end(), {"--dds-discovery", std::string(to_string(discovery))});
  if (socket_buffer_bytes != 0) {
    a.insert(a.end(), {"--dds-socket-buffer", std::to_string(socket_buffer_bytes)});
  }
  return a;
}

void validate(const TransportOptions& o) {
  if (o.domain_id > kMaxDomainId) {
    throw TransportError("DDS domain id " + std::to_string(o.domain_id) + " out of range 0.." +
                         std::to_string(kMaxDomainId));
  }
  // The highest user-unicast port probed, 7400 + 250 d + 11 + 2 (range - 1), must be a port.
  if (7400u + 250u * o.domain_id + 11u + 2u * (o.max_participants_per_host - 1u) > 65535u &&
      o.max_participants_per_host >= 1) {
    throw TransportError("DDS domain " + std::to_string(o.domain_id) + " with " +
                         std::to_string(o.max_participants_per_host) +
                         " participants per host exceeds UDP port 65535; use a lower domain id");
  }
  if (o.max_participants_per_host < 1 || o.max_participants_per_host > kMaxParticipantsPerHost) {
    throw TransportError(
        "max participants per host " + std::to_string(o.max_participants_per_host) +
        " out of range 1.." + std::to_string(kMaxParticipantsPerHost) +
        " (participant ids >= " + std::to_string(kMaxParticipantsPerHost) + " use the next domain's ports; for more participants per host "
        "use a Fast DDS discovery server through an XML profile)");
  }
  if (o.discovery == Discovery::kServer && o.mode != TransportMode::kLoopback) {
    throw TransportError("--dds-discovery server is a loopback-mode option (with an interface or "
                         "an XML profile, configure a discovery server in the profile)");
  }
  switch (o.mode) {
    case TransportMode::kLoopback:
      if (!o.interface_address.empty() || !o.profile_file.empty() || !o.peers.empty()) {
        throw TransportError(
            "loopback mode takes no interface address, peers or profile file");
      }
      break;
    case TransportMode::kInterface: {
      std::uint32_t net = 0;
      int prefix = 0;
      const bool subnet = parse_ipv4_cidr(o.interface_address, net, prefix);
      if (subnet ? prefix == 0 : (!is_ipv4(o.interface_address) || is_wildcard(o.interface_address))) {
        throw TransportError("--dds-interface needs the IPv4 address of one interface or an IPv4 "
                             "subnet holding exactly one of this host's addresses "
                             "(a.b.c.d/p, p 1..32), got '" + o.interface_address + "'");
      }
      for (const auto& p : o.peers) {
        if (!is_ipv4(p) && !is_host_name(p)) {
          throw TransportError("--dds-peer needs an IPv4 address or a host name, got '" + p + "'");
        }
      }
      if (o.shared_memory) throw TransportError("shared memory is a loopback-mode option");
      break;
    }
    case TransportMode::kXmlProfile:
      if (o.profile_file.empty()) throw TransportError("XML profile mode needs a profile file");
      if (o.shared_memory || !o.peers.empty() || !o.interface_address.empty()) {
        throw TransportError("XML profile mode takes its transports from the profile only");
      }
      break;
  }
}

std::string describe(const TransportOptions& o) {
  std::string s = "domain " + std::to_string(o.domain_id) + ", " + std::string(to_string(o.mode));
  switch (o.mode) {
    case TransportMode::kLoopback:
      s += std::string(" (UDPv4 127.0.0.1") + (o.shared_memory ? " + SHM" : "") + ", ";
      if (o.discovery == Discovery::kServer) {
        s += std::string(o.host_discovery_server ? "discovery server" : "client of the discovery server") +
             " on port " + std::to_string(discovery_server_port(o.domain_id)) + ")";
      } else {
        s += std::to_string(o.max_participants_per_host) + " peers)";
      }
      break;
    case TransportMode::kInterface:
      s += " (UDPv4 " + o.interface_address +
           (o.peers.empty() ? ", multicast discovery)" : ", peers " + join(o.peers, ",") + ")");
      break;
    case TransportMode::kXmlProfile:
      s += " (" + o.profile_file + (o.profile_name.empty() ? "" : ":" + o.profile_name) + ")";
      break;
  }
  return s;
}

PortSpan participant_port_span(const TransportOptions& o) {
  const std::uint32_t base = 7400u + 250u * o.domain_id;
  return {base, base + 11u + 2u * (std::max(o.max_participants_per_host, 1u) - 1u)};
}

std::optional<std::string> ephemeral_port_warning(const TransportOptions& o,
                                                  const std::string& range_file) {
  if (o.mode != TransportMode::kLoopback) return std::nullopt;  // not our port plan
  std::ifstream in(range_file);
  long low = 0, high = 0;
  if (!(in >> low >> high) || low < 1 || high < low) return std::nullopt;
  const PortSpan span = participant_port_span(o);
  if (static_cast<long>(span.last) < low || static_cast<long>(span.first) > high) return std::nullopt;
  return "DDS domain " + std::to_string(o.domain_id) + " uses UDP ports " +
         std::to_string(span.first) + "-" + std::to_string(span.last) +
         ", inside this host's ephemeral port range " + std::to_string(low) + "-" +
         std::to_string(high) + " (" + range_file +
         "): any outgoing socket may take one of them and leave a participant without it "
         "(it then never receives data); prefer a domain whose ports lie outside it (with "
         "Linux's default range: 0..100 or 215..231)";
}


}  // namespace swarm::middleware
