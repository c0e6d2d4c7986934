// Peer names and interface subnets (middleware/peer_resolution.hpp) with an injected
// resolver, interface list, clock and sleep: the syntax checks, the backoff policy, retries
// until every name resolves, the timeout error naming exactly the names that did not, the
// immediate errors; the system resolver only for "localhost" (no DNS query leaves the host).
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "middleware/participant.hpp"
#include "middleware/peer_resolution.hpp"

namespace swarm::middleware {
namespace {

/// A scripted world: `after[name]` = the attempt (0-based) from which `name` resolves to
/// `addresses[name]`; a fake clock that sleep() advances.
struct FakeWorld {
  std::map<std::string, int> after;
  std::map<std::string, std::vector<std::string>> addresses;
  std::map<std::string, int> calls;
  std::vector<std::string> interfaces = {"127.0.0.1", "10.0.3.7"};
  std::vector<double> sleeps;
  std::vector<std::vector<std::string>> waits;
  double clock = 100.0;

  ResolveEnv env() {
    ResolveEnv e;
    e.lookup = [this](const std::string& name) {
      const int call = calls[name]++;
      Lookup l;
      const auto it = after.find(name);
      if (it != after.end() && call >= it->second) {
        l.status = Lookup::Status::kResolved;
        l.addresses = addresses[name];
      } else {
        l.status = Lookup::Status::kNotYet;
        l.error = "Name or service not known";
      }
      return l;
    };
    e.interfaces = [this] { return interfaces; };
    e.now_s = [this] { return clock; };
    e.sleep_s = [this](double s) {
      sleeps.push_back(s);
      clock += s;
    };
    e.on_wait = [this](const std::vector<std::string>& open) { waits.push_back(open); };
    return e;
  }
};

TransportOptions interface_options(std::string iface, std::vector<std::string> peers) {
  TransportOptions o;
  o.mode = TransportMode::kInterface;
  o.interface_address = std::move(iface);
  o.peers = std::move(peers);
  o.max_participants_per_host = 1;
  return o;
}

TEST(PeerNames, HostNameSyntax) {
  for (const char* ok : {"uav-3", "tasks.uav-3", "host-a.local", "sim", "stack_uav-12", "x.",
                         "3com.example", "a1"}) {
    EXPECT_TRUE(is_host_name(ok)) << ok;
  }
  const std::string label64(64, 'a');
  std::string long_name;
  while (long_name.size() < 254) long_name += "abcdefgh.";
  for (const std::string& bad : {std::string(), std::string("-a"), std::string("a-"), std::string("a..b"),
                                 std::string(".a"), std::string("10.0.0"), std::string("1.2.3.4"),
                                 std::string("a b"), std::string("uav/3"), std::string("uav:3"),
                                 std::string("h\xc3\xa9"), label64, long_name, std::string(".")}) {
    EXPECT_FALSE(is_host_name(bad)) << bad;
  }
}

TEST(PeerNames, CidrSyntax) {
  std::uint32_t net = 0;
  int prefix = 0;
  ASSERT_TRUE(parse_ipv4_cidr("10.0.3.0/24", net, prefix));
  EXPECT_EQ(net, 0x0a000300u);
  EXPECT_EQ(prefix, 24);
  EXPECT_TRUE(parse_ipv4_cidr("10.0.3.7/32", net, prefix));
  for (const char* bad : {"10.0.3.1/24", "10.0.3.0/33", "10.0.3.0", "10.0.3.0/", "x/24",
                          "10.0.3.0/2a", "10.0.3.0/024"}) {
    EXPECT_FALSE(parse_ipv4_cidr(bad, net, prefix)) << bad;
  }
}

TEST(PeerNames, BackoffDoublesUpToTheCap) {
  const RetryPolicy p;  // 0.05 s, x2, at most 1 s
  EXPECT_DOUBLE_EQ(p.delay_after(0), 0.05);
  EXPECT_DOUBLE_EQ(p.delay_after(1), 0.1);
  EXPECT_DOUBLE_EQ(p.delay_after(4), 0.8);
  EXPECT_DOUBLE_EQ(p.delay_after(5), 1.0);
  EXPECT_DOUBLE_EQ(p.delay_after(5000), 1.0);
}

TEST(PeerNames, RetriedUntilEveryNameResolves) {
  FakeWorld w;
  w.after = {{"sim", 0}, {"uav-2", 3}, {"tasks.uav-3", 1}};
  w.addresses = {{"sim", {"10.0.3.2"}}, {"uav-2", {"10.0.3.4", "10.0.3.5"}}, {"tasks.uav-3", {"10.0.3.2"}}};
  const auto o = interface_options("10.0.3.0/24", {"sim", "10.0.3.9", "uav-2", "tasks.uav-3"});
  const TransportOptions r = resolve_names(o, RetryPolicy{}, w.env());
  EXPECT_EQ(r.interface_address, "10.0.3.7");
  // In the given order, each name's addresses, duplicates (10.0.3.2) once.
  EXPECT_EQ(r.peers, (std::vector<std::string>{"10.0.3.2", "10.0.3.9", "10.0.3.4", "10.0.3.5"}));
  EXPECT_EQ(w.sleeps, (std::vector<double>{0.05, 0.1, 0.2}));
  EXPECT_EQ(w.calls["sim"], 1);  // a resolved name is not asked again
  EXPECT_EQ(w.calls["uav-2"], 4);
  ASSERT_EQ(w.waits.size(), 1u);  // one log line
  EXPECT_EQ(w.waits[0], (std::vector<std::string>{"tasks.uav-3", "uav-2"}));
  EXPECT_FALSE(has_names(r));
  EXPECT_NO_THROW(validate(r));
}

TEST(PeerNames, TimeoutNamesExactlyThePeersThatDidNotResolve) {
  FakeWorld w;
  w.after = {{"sim", 2}};
  w.addresses = {{"sim", {"10.0.3.2"}}};
  RetryPolicy p;
  p.timeout_s = 5;
  const auto o = interface_options("10.0.3.7", {"sim", "uav-7", "uav-9.local"});
  try {
    resolve_names(o, p, w.env());
    FAIL() << "no error";
  } catch (const PeerResolutionError& e) {
    EXPECT_STREQ(e.what(),
                 "DDS peers uav-7, uav-9.local did not resolve within 5 s (uav-7: Name or "
                 "service not known; uav-9.local: Name or service not known)");
  }
  double slept = 0;
  for (double s : w.sleeps) slept += s;
  EXPECT_NEAR(slept, 5.0, 1e-9);  // never past the timeout
  EXPECT_LE(w.sleeps.back(), 1.0);
  EXPECT_EQ(w.calls["sim"], 3);
}

TEST(PeerNames, ZeroTimeoutIsOneAttempt) {
  FakeWorld w;
  RetryPolicy p;
  p.timeout_s = 0;
  EXPECT_THROW(resolve_names(interface_options("10.0.3.7", {"uav-1"}), p, w.env()), PeerResolutionError);
  EXPECT_EQ(w.calls["uav-1"], 1);
  EXPECT_TRUE(w.sleeps.empty());
}

TEST(PeerNames, AFailedLookupIsAnErrorAtOnce) {
  FakeWorld w;
  ResolveEnv e = w.env();
  e.lookup = [](const std::string&) {
    Lookup l;
    l.status = Lookup::Status::kFailed;
    l.error = "Memory allocation failure";
    return l;
  };
  try {
    resolve_names(interface_options("10.0.3.7", {"uav-1"}), RetryPolicy{}, e);
    FAIL() << "no error";
  } catch (const PeerResolutionError& e) {
    EXPECT_STREQ(e.what(), "DDS peer 'uav-1' cannot be resolved: Memory allocation failure");
  }
  EXPECT_TRUE(w.sleeps.empty());
}

TEST(PeerNames, BadSyntaxIsAnErrorBeforeAnyLookup) {
  FakeWorld w;
  for (const std::string& bad : {std::string("bad name"), std::string("-x"), std::string("10.0.0")}) {
    try {
      resolve_names(interface_options("10.0.3.7", {"sim", bad}), RetryPolicy{}, w.env());
      FAIL() << bad;
    } catch (const TransportError& e) {
      EXPECT_NE(std::string(e.what()).find("'" + bad + "'"), std::string::npos) << e.what();
    }
  }
  EXPECT_TRUE(w.calls.empty());
}

TEST(PeerNames, InterfaceSubnetNeedsExactlyOneLocalAddress) {
  FakeWorld w;
  RetryPolicy p;
  p.timeout_s = 2;
  try {
    resolve_names(interface_options("10.9.0.0/16", {}), p, w.env());
    FAIL() << "no error";
  } catch (const PeerResolutionError& e) {
    EXPECT_STREQ(e.what(), "the DDS interface subnet did not resolve within 2 s (--dds-interface "
                           "10.9.0.0/16: no local address inside it (this host has 127.0.0.1, "
                           "10.0.3.7))");
  }
  w.interfaces = {"10.0.3.7", "10.0.3.8"};
  try {
    resolve_names(interface_options("10.0.3.0/24", {}), p, w.env());
    FAIL() << "no error";
  } catch (const PeerResolutionError& e) {
    EXPECT_STREQ(e.what(), "--dds-interface 10.0.3.0/24 holds 2 of this host's addresses (10.0.3.7, "
                           "10.0.3.8); give one address or a narrower subnet");
  }
  // The address appears later (a container's interface coming up): retried.
  FakeWorld late;
  late.interfaces = {};
  ResolveEnv e = late.env();
  int asked = 0;
  e.interfaces = [&asked] {
    return ++asked < 3 ? std::vector<std::string>{} : std::vector<std::string>{"10.0.3.7"};
  };
  EXPECT_EQ(resolve_names(interface_options("10.0.3.0/24", {"10.0.3.2"}), p, e).interface_address,
            "10.0.3.7");
  EXPECT_EQ(asked, 3);
  EXPECT_EQ(late.waits.at(0), (std::vector<std::string>{"--dds-interface 10.0.3.0/24"}));
}

TEST(PeerNames, NothingToResolveWithoutNames) {
  FakeWorld w;
  const TransportOptions loopback;
  EXPECT_FALSE(has_names(loopback));
  EXPECT_EQ(resolve_names(loopback, RetryPolicy{}, w.env()).to_args(), loopback.to_args());
  const auto literal = interface_options("10.0.3.7", {"10.0.3.2"});
  EXPECT_FALSE(has_names(literal));
  EXPECT_EQ(resolve_names(literal, RetryPolicy{}, w.env()).peers, literal.peers);
  EXPECT_TRUE(w.calls.empty());
  EXPECT_TRUE(has_names(interface_options("10.0.3.0/24", {})));
  EXPECT_TRUE(has_names(interface_options("10.0.3.7", {"sim"})));
}

TEST(PeerNames, SystemResolverAndInterfaces) {
  const Lookup l = getaddrinfo_ipv4("localhost");  // /etc/hosts, no DNS query
  ASSERT_EQ(l.status, Lookup::Status::kResolved) << l.error;
  EXPECT_NE(std::find(l.addresses.begin(), l.addresses.end(), "127.0.0.1"), l.addresses.end());
  const auto local = local_ipv4_addresses();
  EXPECT_NE(std::find(local.begin(), local.end(), "127.0.0.1"), local.end());
}

TEST(PeerNames, ParticipantQosRefusesUnresolvedNames) {
  auto o = interface_options("10.0.3.7", {"uav-3"});
  EXPECT_THROW(make_participant_qos("t", o), TransportError);
  // create_participant resolves first: a subnet with no local address, no retry time.
  o = interface_options("198.18.250.0/24", {});
  o.name_timeout_s = 0;
  try {
    create_participant("t", o);
    FAIL() << "no error";
  } catch (const PeerResolutionError& e) {
    EXPECT_NE(std::string(e.what()).find("198.18.250.0/24: no local address inside it"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace swarm::middleware
