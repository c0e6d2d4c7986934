// The live view without DDS (viewer/live_run.hpp, viewer/live_server.hpp): samples become
// frames (cm, target ids, min separation, targets), the frame bound, events from status
// changes, the poll protocol, and the HTTP server on 127.0.0.1 (pages, polls, Host check,
// a port in use).
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <string>

#include "viewer/live_run.hpp"
#include "viewer/live_server.hpp"

namespace swarm::viewer {
namespace {

using nlohmann::json;

const char* kScenario = R"(name: live_unit
params: {dt: 0.1, t_end: 2, D: {l: 80, w: 80}}
uavs:
  - {id: 3, x: 30, y: 5, z: 20, theta_deg: 180, v: 10}
  - {id: 7, x: -30, y: 0, z: 20, theta_deg: 0, v: 10}
targets:
  - {id: 4, x: 10, y: 0}
  - {id: 9, x: -10, y: 0}
)";

constexpr std::uint64_t kRun = 0xabcdef0123456789ull;

Scenario scenario() { return parse_scenario(kScenario, "live_unit.yaml"); }

LiveSample sample(std::int64_t tick, double x0 = 1.234, VehicleStatus s1 = VehicleStatus::kActive) {
  LiveSample s;
  s.run_id = kRun;
  s.tick = tick;
  s.uavs = {{.id = 3, .x = x0, .y = 2, .z = 20, .theta = 0, .gamma_x = 5, .gamma_y = 2, .target_index = 1},
            {.id = 7, .x = x0 + 3, .y = 6, .z = 20, .theta = 0, .gamma_x = 9, .gamma_y = 6, .target_index = -1,
             .status = s1}};
  return s;
}

json poll(const LiveRun& run, std::int64_t after = 0, std::int64_t events = 0) {
  return json::parse(run.poll_json(after, events));
}

TEST(LiveRun, SamplesBecomeFramesInCentimetresWithTargetIdsAndSeparation) {
  LiveRun run(scenario(), kRun, "lockstep", 7);
  EXPECT_EQ(run.phase(), LivePhase::kGathering);
  ASSERT_TRUE(run.add(sample(0)));
  ASSERT_TRUE(run.add(sample(5, 2.0)));
  EXPECT_EQ(run.phase(), LivePhase::kRunning);
  const json j = poll(run);
  EXPECT_EQ(j["status"]["run_id"], "abcdef0123456789");
  EXPECT_EQ(j["status"]["tick"], 5);
  EXPECT_EQ(j["status"]["ticks"], 21);
  EXPECT_EQ(j["status"]["domain"], 7);
  EXPECT_EQ(j["frames"]["frame_ticks"], json({0, 5}));
  EXPECT_EQ(j["frames"]["seqs"], json({1, 2}));
  // 2 frames x 2 UAVs x 5 values x 4 bytes = 80 bytes = 108 base64 characters.
  EXPECT_EQ(j["frames"]["positions"].get<std::string>().size(), 108u);
  // Target INDEX 1 is target id 9; -1 stays the centroid.
  EXPECT_EQ(j["frames"]["assign"], json({0, 0, 9, 1, 0, -1}));
  EXPECT_NEAR(j["frames"]["min_sep"][0].get<double>(), 5.0, 1e-9);  // (3, 4, 0)
  // Only what is new after a sequence number.
  const json later = poll(run, 1);
  EXPECT_EQ(later["frames"]["frame_ticks"], json({5}));
  EXPECT_EQ(poll(run, 2)["frames"]["frame_ticks"], json::array());
}

TEST(LiveRun, RefusesOtherRunsOldTicksAndForeignUavs) {
  LiveRun run(scenario(), kRun, "realtime", 0);
  ASSERT_TRUE(run.add(sample(3)));
  EXPECT_FALSE(run.add(sample(3)));   // not after the newest tick
  EXPECT_FALSE(run.add(sample(2)));
  EXPECT_FALSE(run.add(sample(21)));  // beyond the last tick (20)
  LiveSample other = sample(4);
  other.run_id = 1;
  EXPECT_FALSE(run.add(other));
  LiveSample wrong = sample(4);
  wrong.uavs[1].id = 8;
  EXPECT_FALSE(run.add(wrong));
  wrong.uavs.pop_back();
  EXPECT_FALSE(run.add(wrong));
  EXPECT_EQ(run.samples(), 1);
  EXPECT_TRUE(run.add(sample(20)));
}

TEST(LiveRun, EventsAreStatusChangesBetweenSamples) {
  LiveRun run(scenario(), kRun, "lockstep", 0);
  ASSERT_TRUE(run.add(sample(0, 1, VehicleStatus::kLost)));  // not active in the first sample
  ASSERT_TRUE(run.add(sample(1, 1, VehicleStatus::kLost)));
  ASSERT_TRUE(run.add(sample(2, 1, VehicleStatus::kActive)));
  LiveSample f = sample(3);
  f.uavs[0].failsafe = true;
  ASSERT_TRUE(run.add(f));
  const json events = poll(run)["events"];
  ASSERT_EQ(events.size(), 3u);
  EXPECT_EQ(events[0]["event"], "lost");
  EXPECT_EQ(events[0]["uav"], 7);
  EXPECT_EQ(events[1]["event"], "rejoined");
  EXPECT_NEAR(events[1]["t"].get<double>(), 0.2, 1e-12);
  EXPECT_EQ(events[2]["event"], "failsafe_entered");
  EXPECT_EQ(poll(run, 0, 2)["events"].size(), 1u);
  EXPECT_EQ(poll(run)["status"]["events_total"], 3);
  // A minimum separation of one active body is none.
  EXPECT_TRUE(poll(run)["frames"]["min_sep"][0].is_null());
}

TEST(LiveRun, HoldsAtMostTheReplayFramesDroppingEverySecond) {
  ReplayOptions o;
  o.max_frames = 4;
  LiveRun run(scenario(), kRun, "lockstep", 0, o);
  for (std::int64_t k = 0; k <= 8; ++k) ASSERT_TRUE(run.add(sample(k)));
  // 0 1 2 3 | 4 arrives: 0 2 4 | 5: 0 2 4 5 | 6: 0 4 6 | 7: 0 4 6 7 | 8: 0 6 8
  EXPECT_EQ(run.frames_held(), 3u);
  const json j = poll(run);
  EXPECT_EQ(j["frames"]["frame_ticks"], json({0, 6, 8}));
  EXPECT_EQ(j["status"]["samples"], 9);
  // Sequence numbers are never reused: the newest is the 9th sample.
  EXPECT_EQ(j["frames"]["seqs"].back(), 9);
}

TEST(LiveRun, PhasesAndThePage) {
  LiveRun run(scenario(), kRun, "lockstep", 3);
  run.set_phase(LivePhase::kFinished);
  run.set_phase(LivePhase::kSimGone);  // the sim leaving after the end is no news
  EXPECT_EQ(run.phase(), LivePhase::kFinished);
  const std::string page = run.page();
  EXPECT_NE(page.find("connect-src 'self'"), std::string::npos);
  EXPECT_NE(page.find("\"live\":{"), std::string::npos);
  EXPECT_EQ(page.find("@SWARM_REPLAY_DATA@"), std::string::npos);
  LiveRun gone(scenario(), kRun, "lockstep", 3);
  gone.set_phase(LivePhase::kSimGone);
  gone.set_phase(LivePhase::kRunning);
  EXPECT_EQ(gone.phase(), LivePhase::kSimGone);
}

// A minimal HTTP/1.1 GET on 127.0.0.1: the status line and the body.
std::pair<std::string, std::string> get(int port, const std::string& path, const std::string& host = "") {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(s, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(s);
    return {"connect failed", ""};
  }
  const std::string h = host.empty() ? "127.0.0.1:" + std::to_string(port) : host;
  const std::string req = "GET " + path + " HTTP/1.1\r\nHost: " + h + "\r\nConnection: close\r\n\r\n";
  if (::send(s, req.data(), req.size(), 0) < 0) return {"send failed", ""};
  std::string resp;
  char buf[65536];
  for (ssize_t got; (got = ::recv(s, buf, sizeof buf, 0)) > 0;) resp.append(buf, static_cast<std::size_t>(got));
  ::close(s);
  const auto line_end = resp.find("\r\n");
  const auto body = resp.find("\r\n\r\n");
  return {resp.substr(0, line_end), body == std::string::npos ? "" : resp.substr(body + 4)};
}

TEST(LiveServer, ServesTheWaitingPageThenTheRunAndPolls) {
  LiveServer server(0);
  ASSERT_GT(server.port(), 0);
  EXPECT_EQ(server.url(), "http://127.0.0.1:" + std::to_string(server.port()) + "/");
  server.set_waiting_message("waiting for <domain 5>");
  auto [status, body] = get(server.port(), "/");
  EXPECT_EQ(status, "HTTP/1.1 200 OK");
  EXPECT_NE(body.find("waiting for &lt;domain 5&gt;"), std::string::npos);
  EXPECT_EQ(get(server.port(), "/live.json").first, "HTTP/1.1 503 Service Unavailable");

  auto run = std::make_shared<LiveRun>(scenario(), kRun, "lockstep", 5);
  ASSERT_TRUE(run->add(sample(0)));
  server.serve(run);
  std::tie(status, body) = get(server.port(), "/");
  EXPECT_EQ(status, "HTTP/1.1 200 OK");
  EXPECT_NE(body.find("live_unit"), std::string::npos);
  std::tie(status, body) = get(server.port(), "/live.json?after=0&events=0");
  EXPECT_EQ(status, "HTTP/1.1 200 OK");
  EXPECT_EQ(json::parse(body)["frames"]["frame_ticks"], json({0}));
  EXPECT_EQ(json::parse(get(server.port(), "/live.json?after=1").second)["frames"]["frame_ticks"], json::array());
  EXPECT_EQ(get(server.port(), "/nothing").first, "HTTP/1.1 404 Not Found");
  // Another host name (DNS rebinding) is refused.
  EXPECT_EQ(get(server.port(), "/", "evil.example:" + std::to_string(server.port())).first, "HTTP/1.1 403 Forbidden");
  EXPECT_EQ(get(server.port(), "/", "localhost:" + std::to_string(server.port())).first, "HTTP/1.1 200 OK");
  EXPECT_GE(server.requests(), 8);
}

TEST(LiveServer, APortInUseIsAClearError) {
  LiveServer first(0);
  try {
    LiveServer second(first.port());
    FAIL() << "a second server listened on port " << first.port();
  } catch (const PortError& e) {
    EXPECT_NE(std::string(e.what()).find("127.0.0.1:" + std::to_string(first.port()) + ": in use"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(LiveServer(70000), PortError);
}

TEST(LiveServer, ListensOnLoopbackOnly) {
  LiveServer server(0);
  // Nothing answers on the same port of another local address (0.0.0.0 would).
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(server.port()));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK + 1);  // 127.0.0.2: loopback too, but not the bound address
  EXPECT_NE(::connect(s, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  ::close(s);
}

}  // namespace
}  // namespace swarm::viewer
