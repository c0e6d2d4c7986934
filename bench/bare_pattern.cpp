// bare_pattern: the lockstep tick protocol of dds-swarm as bare Fast DDS, with no computation.
//
// The baseline of BENCHMARKS.md "Distributed lockstep": the same IDL types, topic names and
// QoS (middleware/topics.hpp) and the same loopback-only participants
// (middleware/participant.hpp) as swarm-sim / swarm-agent, and per tick the same messages in
// the same order:
//
//   sim    writes TickInfo(k) and UavState(k) of every UAV on swarm/uav_state/<id>
//   agent  on its UavState(k): writes its TargetDistances(k) row; waits for the rows of all
//          other agents; writes its Pose(k) if some agent needs it; waits for the poses of its
//          peers; writes Control(k)
//   sim    waits for every Control(k), then tick k + 1
//
// but no scenario, no maths, no recording. Joining: each agent creates its endpoints, waits
// until every one of them has matched all its remote ends, and writes AgentStatus READY; the
// sim starts tick 0 once all N are READY and its own endpoints have matched (join_s = time
// until all matched; swarm-sim's join_s also holds the agents' scenario fetch and 1 s
// duplicate-id check). The sim
// measures what swarm-sim writes to summary.json "distributed": ticks_per_s (ticks over the
// wall time from tick 0 to the last tick), tick_latency_ms p50 / p99 (from writing TickInfo(k)
// to holding every Control(k)).
//
// --status-mesh adds what swarm-agent has beyond the tick: an AgentStatus reader in every
// agent (so each agent's AgentStatus writer, asserted by the LivelinessKeeper every 0.15 s,
// has N readers instead of 1).
//
// Pose traffic. --scenario FILE (run only; the like-for-like baseline of BENCHMARKS.md):
// replay that scenario's lockstep pose traffic exactly — N, ticks and targets come from the
// scenario, and before the run bench/pose_schedule.cpp computes from its in-process run,
// with swarm-agent's own calls, every agent's pose peers and Pose writer re-addressing tick
// by tick (written to <logs>/pose_schedule.txt or a temp file, passed to the children as
// --pose-schedule). Each agent then reads its Pose in partition pose_partition(id), writes
// through a publisher in its recipients' partitions, re-addresses it when swarm-agent
// would, writes its Pose when it has peers and waits for its peers' poses, as swarm-agent.
//
// Without --scenario, a fixed fan-out (--pose-peers): which agents need whose pose. Default
// (no --pose-partitions): every Pose goes to every agent and each waits for its peers'
// only. --pose-partitions: neighbour-only delivery by DDS partitions (an older scheme: the
// Pose writer's publisher has partition "from/<own id>", an agent's Pose reader's
// subscriber has "from/<j>" for each peer j).
//
//   bare_pattern run   --scenario bench/scenarios/lattice_10.yaml --status-mesh --domain 150
//   bare_pattern run   --n 10 --ticks 301 --domain 150 [--pose-peers grid:5] [--pose-partitions]
//   bare_pattern sim   --n 10 --ticks 301 --domain 150 --json out.json   (processes by hand)
//   bare_pattern agent --id 3 --n 10 --domain 150
//
// `run` starts the sim and the N agents as child processes of itself (loopback DDS only),
// bounds every wait, reaps every child, and prints the sim's JSON result on stdout.
// Exit status: 0 ok, 1 run failure, 2 bad arguments, 130 interrupted.

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>

#include "middleware/dds_node.hpp"
#include "middleware/liveliness_keeper.hpp"
#include "bench/pose_schedule.hpp"
#include "common/scenario.hpp"
#include "middleware/participant.hpp"
#include "middleware/topics.hpp"
#include "idl/swarm_msgs.h"
#include "idl/swarm_msgsPubSubTypes.h"

namespace {

namespace fdds = eprosima::fastdds::dds;
namespace msgs = swarm::msgs;
namespace mw = swarm::middleware;
using Clock = std::chrono::steady_clock;

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitBadArgs = 2;
constexpr int kExitInterrupted = 130;
constexpr auto kPoll = std::chrono::milliseconds(50);

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// ---- pose fan-out ---------------------------------------------------------------------------

/// Who needs whose pose. Ids are 1..n.
struct PoseFanout {
  enum class Kind { kAll, kNone, kNearest, kGrid };
  Kind kind = Kind::kAll;
  int param = 0;  ///< kNearest: K; kGrid: columns
  std::string text = "all";
};

PoseFanout parse_fanout(const std::string& s) {
  PoseFanout f;
  f.text = s;
  auto positive = [&](const std::string& digits) {
    if (digits.empty() || digits.size() > 6 ||
        !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) {
      throw std::invalid_argument("--pose-peers: expected all | none | K | grid:COLUMNS, got '" +
                                  s + "'");
    }
    const int v = std::stoi(digits);
    if (v < 1) throw std::invalid_argument("--pose-peers: " + s + " must be >= 1");
    return v;
  };
  if (s == "all") {
    f.kind = PoseFanout::Kind::kAll;
  } else if (s == "none") {
    f.kind = PoseFanout::Kind::kNone;
  } else if (s.rfind("grid:", 0) == 0) {
    f.kind = PoseFanout::Kind::kGrid;
    f.param = positive(s.substr(5));
  } else {
    f.kind = PoseFanout::Kind::kNearest;
    f.param = positive(s);
  }
  return f;
}

/// The peers whose poses agent `id` waits for, increasing.
///   all        every other agent
///   none       nobody (no Pose is written)
///   K          the K nearest ids on the ring 1..n (distance 1 first, +1 before -1)
///   grid:C     ids laid out row by row on C columns; the 8 surrounding cells (the bench
///              lattice scenarios: UAVs 20 m apart, repulsion reach ~30 m)
std::vector<int> pose_peers(const PoseFanout& f, int n, int id) {
  std::vector<int> peers;
  switch (f.kind) {
    case PoseFanout::Kind::kAll:
      for (int j = 1; j <= n; ++j) {
        if (j != id) peers.push_back(j);
      }
      break;
    case PoseFanout::Kind::kNone:
      break;
    case PoseFanout::Kind::kNearest: {
      const int k = std::min(f.param, n - 1);
      for (int d = 1; static_cast<int>(peers.size()) < k; ++d) {
        for (int j : {(id - 1 + d) % n + 1, ((id - 1 - d) % n + n) % n + 1}) {
          if (j != id && static_cast<int>(peers.size()) < k &&
              std::find(peers.begin(), peers.end(), j) == peers.end()) {
            peers.push_back(j);
          }
        }
      }
      std::sort(peers.begin(), peers.end());
      break;
    }
    case PoseFanout::Kind::kGrid: {
      const int cols = f.param;
      const int r = (id - 1) / cols, c = (id - 1) % cols;
      for (int j = 1; j <= n; ++j) {
        const int rj = (j - 1) / cols, cj = (j - 1) % cols;
        if (j != id && std::abs(rj - r) <= 1 && std::abs(cj - c) <= 1) peers.push_back(j);
      }
      break;
    }
  }
  return peers;
}

/// Whether some agent waits for the pose of `id` (then `id` writes one per tick).
bool pose_needed(const PoseFanout& f, int n, int id) {
  for (int j = 1; j <= n; ++j) {
    if (j == id) continue;
    const auto p = pose_peers(f, n, j);
    if (std::binary_search(p.begin(), p.end(), id)) return true;
  }
  return false;
}

std::string partition_of(int id) { return "from/" + std::to_string(id); }

// ---- options --------------------------------------------------------------------------------

struct Options {
  int n = 3;
  int id = 0;
  long long ticks = 301;
  int targets = 4;
  std::string fanout_text = "all";
  PoseFanout fanout;
  bool partitions = false;
  bool status_mesh = false;
  double join_timeout_s = 120.0;
  double stall_timeout_s = 30.0;
  double run_timeout_s = 900.0;
  std::string json_file;
  std::string log_dir;
  std::string scenario;       // run --scenario: replay this scenario's pose traffic
  std::string schedule_file;  // sim / agent --pose-schedule (run writes it)
  std::optional<swarm::bench::PoseSchedule> schedule;
  double heartbeat_period_s = 0.0;  // 0: as swarm, heartbeat_period_for(n)
  mw::TransportOptions transport;  // loopback only: --domain, --dds-shm, --dds-max-participants
};

/// The arguments a child process (sim or agent) gets from `run`.
std::vector<std::string> common_args(const Options& o) {
  std::vector<std::string> a = {"--n", std::to_string(o.n), "--ticks", std::to_string(o.ticks),
                                "--targets", std::to_string(o.targets), "--pose-peers",
                                o.fanout_text, "--domain", std::to_string(o.transport.domain_id),
                                "--join-timeout", std::to_string(o.join_timeout_s),
                                "--stall-timeout", std::to_string(o.stall_timeout_s),
                                "--dds-max-participants",
                                std::to_string(o.transport.max_participants_per_host)};
  if (o.partitions) a.push_back("--pose-partitions");
  if (!o.schedule_file.empty()) a.insert(a.end(), {"--pose-schedule", o.schedule_file});
  if (o.status_mesh) a.push_back("--status-mesh");
  if (o.transport.shared_memory) a.push_back("--dds-shm");
  a.insert(a.end(), {"--heartbeat-period", std::to_string(o.heartbeat_period_s)});
  if (o.transport.discovery == mw::Discovery::kServer) {
    a.insert(a.end(), {"--dds-discovery", "server"});
  }
  if (o.transport.socket_buffer_bytes != 0) {
    a.insert(a.end(), {"--dds-socket-buffer", std::to_string(o.transport.socket_buffer_bytes)});
  }
  return a;
}

/// Waits on `cv` until `ready()`, g_stop, or `timeout_s`. Returns ready().
template <class Ready>
bool wait_until(std::unique_lock<std::mutex>& lock, std::condition_variable& cv, double timeout_s,
                Ready ready) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(timeout_s));
  while (!ready()) {
    if (g_stop.load() || Clock::now() >= deadline) return false;
    cv.wait_for(lock, kPoll);
  }
  return true;
}

int matched(fdds::DataWriter* w) {
  fdds::PublicationMatchedStatus st;
  return w->get_publication_matched_status(st) == ReturnCode_t::RETCODE_OK ? st.current_count : -1;
}
int matched(fdds::DataReader* r) {
  fdds::SubscriptionMatchedStatus st;
  return r->get_subscription_matched_status(st) == ReturnCode_t::RETCODE_OK ? st.current_count : -1;
}

/// Polls `done()` every 10 ms until it holds, g_stop, or `timeout_s`. Returns done().
template <class Done>
bool poll_until(double timeout_s, Done done) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(timeout_s));
  while (!done()) {
    if (g_stop.load() || Clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

// ---- sim --------------------------------------------------------------------------------------

int run_sim(const Options& o) {
  const int n = o.n;
  const mw::QosSizing sizing{n, mw::RunMode::kLockstep, 8, o.heartbeat_period_s,
                            mw::liveliness_lease_for(n)};
  std::mutex m;
  std::condition_variable cv;
  std::set<int> ready;
  std::set<int> controls;  // uav ids of Control(current_tick)
  std::int64_t current_tick = -1;

  mw::SampleListener<msgs::AgentStatus> status_listener;
  status_listener.on_sample = [&](const msgs::AgentStatus& s, const fdds::SampleInfo&) {
    std::lock_guard lock(m);
    if (s.state() == msgs::AGENT_READY && s.uav_id() >= 1 && s.uav_id() <= n) ready.insert(s.uav_id());
    cv.notify_all();
  };
  mw::SampleListener<msgs::Control> control_listener;
  control_listener.on_sample = [&](const msgs::Control& c, const fdds::SampleInfo&) {
    std::lock_guard lock(m);
    if (c.tick() == current_tick) controls.insert(c.uav_id());
    cv.notify_all();
  };

  std::unique_ptr<mw::DdsNode> node;
  fdds::DataWriter* tick_writer = nullptr;
  fdds::DataReader *status_reader = nullptr, *control_reader = nullptr;
  std::vector<fdds::DataWriter*> state_writers;
  std::unique_ptr<mw::LivelinessKeeper> keeper;
  try {
    mw::TransportOptions transport = o.transport;
    transport.host_discovery_server = true;  // with --dds-discovery server, as swarm-sim
    node = std::make_unique<mw::DdsNode>("bare-sim", transport);
    tick_writer = node->make_writer(mw::TopicId::kTickInfo, sizing);
    for (int id = 1; id <= n; ++id) {
      state_writers.push_back(node->make_writer(
          mw::TopicId::kUavState, sizing, mw::get_uav_state_topic(node->participant(), id, sizing)));
    }
    status_reader = node->make_reader(mw::TopicId::kAgentStatus, sizing, &status_listener);
    control_reader = node->make_reader(mw::TopicId::kControl, sizing, &control_listener);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "[bare-sim] cannot start DDS: %s\n", e.what());
    return kExitFailure;
  }
  keeper = std::make_unique<mw::LivelinessKeeper>(sizing.liveliness_lease_s *
                                                  mw::kLivelinessPeriodFraction);  // as swarm-sim: TickInfo has a lease
  keeper->add(tick_writer);
  auto finish = [&](int code) {
    keeper.reset();  // before the writers go
    return code;
  };

  const auto join_start = Clock::now();
  {
    std::unique_lock lock(m);
    if (!wait_until(lock, cv, o.join_timeout_s, [&] { return static_cast<int>(ready.size()) == n; })) {
      if (g_stop.load()) return finish(kExitInterrupted);
      std::fprintf(stderr, "[bare-sim] only %zu of %d agents READY within %.1f s\n", ready.size(), n,
                   o.join_timeout_s);
      return finish(kExitFailure);
    }
  }
  // READY means an agent has matched all its endpoints; the sim's side of them as well:
  const bool all_matched = poll_until(o.join_timeout_s - seconds_since(join_start), [&] {
    if (matched(tick_writer) < n || matched(control_reader) < n || matched(status_reader) < n) return false;
    return std::all_of(state_writers.begin(), state_writers.end(),
                       [](fdds::DataWriter* w) { return matched(w) >= 1; });
  });
  if (!all_matched) {
    if (g_stop.load()) return finish(kExitInterrupted);
    std::fprintf(stderr, "[bare-sim] the sim's endpoints did not all match within %.1f s\n", o.join_timeout_s);
    return finish(kExitFailure);
  }
  const double join_s = seconds_since(join_start);
  std::fprintf(stderr, "[bare-sim] all %d agents READY and every endpoint matched in %.2f s\n", n, join_s);

  std::vector<int> roster;
  for (int id = 1; id <= n; ++id) roster.push_back(id);
  std::vector<double> lat_ms;
  lat_ms.reserve(static_cast<std::size_t>(o.ticks));
  const auto run_start = Clock::now();
  for (std::int64_t k = 0; k < o.ticks; ++k) {
    const auto tick_start = Clock::now();
    {
      std::lock_guard lock(m);
      current_tick = k;
      controls.clear();
    }
    msgs::TickInfo t;
    t.run_id(1);
    t.tick(k);
    t.t(static_cast<double>(k) * 0.01);
    t.round(0);
    t.roster(roster);
    t.finished(false);
    tick_writer->write(&t);
    keeper->note_write(tick_writer);
    for (int id = 1; id <= n; ++id) {
      msgs::UavState st;
      st.uav_id(id);
      st.run_id(1);
      st.tick(k);
      st.t(t.t());
      st.rz(20.0);
      st.status(msgs::ACTIVE);
      state_writers[static_cast<std::size_t>(id - 1)]->write(&st);
    }
    std::unique_lock lock(m);
    if (!wait_until(lock, cv, o.stall_timeout_s, [&] { return static_cast<int>(controls.size()) == n; })) {
      if (g_stop.load()) return finish(kExitInterrupted);
      std::fprintf(stderr, "[bare-sim] tick %lld stalled %.1f s with %zu of %d controls\n",
                   static_cast<long long>(k), o.stall_timeout_s, controls.size(), n);
      return finish(kExitFailure);
    }
    lat_ms.push_back(seconds_since(tick_start) * 1e3);
  }
  const double wall = seconds_since(run_start);
  {
    msgs::TickInfo t;
    t.run_id(1);
    t.tick(o.ticks);
    t.finished(true);
    tick_writer->write(&t);
  }

  std::vector<double> sorted = lat_ms;
  std::sort(sorted.begin(), sorted.end());
  // The same percentile rule as swarm-sim's summary.json.
  auto pct = [&](double q) {
    return sorted.empty() ? 0.0
                          : sorted[static_cast<std::size_t>(q * static_cast<double>(sorted.size() - 1))];
  };
  double mean = 0.0;
  for (double v : lat_ms) mean += v;
  mean = lat_ms.empty() ? 0.0 : mean / static_cast<double>(lat_ms.size());
  // What the pose pattern amounted to: agents that write poses, mean peers per agent and
  // tick, and poses delivered (the schedule's; without one, every tick alike).
  int pose_writers = 0;
  double mean_peers = 0.0;
  std::uint64_t pose_deliveries = 0;
  if (o.schedule) {
    for (const auto& agent : o.schedule->steps) {
      pose_writers += std::any_of(agent.begin(), agent.end(),
                                  [](const swarm::bench::PoseStep& st) { return !st.peers.empty(); });
    }
    mean_peers = o.schedule->mean_pose_peers();
    pose_deliveries = o.schedule->pose_deliveries();
  } else {
    std::size_t pose_links = 0;
    for (int id = 1; id <= n; ++id) {
      const bool writes = pose_needed(o.fanout, n, id);
      pose_writers += writes ? 1 : 0;
      pose_links += pose_peers(o.fanout, n, id).size();
      if (writes) {  // to every agent, or (partitions) to those that need it
        int to = 0;
        for (int j = 1; j <= n; ++j) {
          const auto pj = pose_peers(o.fanout, n, j);
          to += j != id && (!o.partitions || std::binary_search(pj.begin(), pj.end(), id)) ? 1 : 0;
        }
        pose_deliveries += static_cast<std::uint64_t>(to) * static_cast<std::uint64_t>(o.ticks);
      }
    }
    mean_peers = static_cast<double>(pose_links) / n;
  }
  char json[1024];
  std::snprintf(json, sizeof json,
                "{\"program\": \"bare_pattern\", \"agents\": %d, \"ticks\": %lld, \"targets\": %d, "
                "\"pose_peers\": \"%s\", \"pose_partitions\": %s, \"status_mesh\": %s, \"pose_writers\": %d, "
                "\"mean_pose_peers\": %.3f, \"pose_deliveries\": %llu, \"domain\": %u, \"join_s\": %.4f, \"wall_s\": %.4f, "
                "\"ticks_per_s\": %.3f, \"tick_latency_ms\": {\"p50\": %.4f, \"p99\": %.4f, "
                "\"max\": %.4f, \"mean\": %.4f}}\n",
                n, static_cast<long long>(o.ticks), o.targets, o.schedule ? "schedule" : o.fanout_text.c_str(),
                o.partitions ? "true" : "false", o.status_mesh ? "true" : "false", pose_writers,
                mean_peers, static_cast<unsigned long long>(pose_deliveries), o.transport.domain_id, join_s, wall,
                static_cast<double>(o.ticks) / wall, pct(0.5), pct(0.99), sorted.empty() ? 0.0 : sorted.back(),
                mean);
  if (o.json_file.empty()) {
    std::fputs(json, stdout);
    std::fflush(stdout);
  } else {
    std::ofstream out(o.json_file, std::ios::trunc);
    out << json;
    if (!out) {
      std::fprintf(stderr, "[bare-sim] cannot write %s\n", o.json_file.c_str());
      return finish(kExitFailure);
    }
  }
  std::fprintf(stderr, "[bare-sim] %lld ticks in %.2f s: %.0f ticks/s, p50 %.3f ms, p99 %.3f ms\n",
               static_cast<long long>(o.ticks), wall, static_cast<double>(o.ticks) / wall, pct(0.5),
               pct(0.99));
  // As swarm-sim: give the agents a moment to read the final TickInfo (and make sure they
  // have: after the timing, so it costs the figures nothing).
  tick_writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  return finish(kExitOk);
}

// ---- agent ------------------------------------------------------------------------------------

int run_agent(const Options& o) {
  const int n = o.n, id = o.id;
  const mw::QosSizing sizing{n, mw::RunMode::kLockstep, 8, o.heartbeat_period_s,
                            mw::liveliness_lease_for(n)};
  const swarm::bench::PoseSchedule* schedule = o.schedule ? &*o.schedule : nullptr;
  // Without a schedule the peers are the same every tick.
  const std::vector<int> fixed_peers = schedule ? std::vector<int>{} : pose_peers(o.fanout, n, id);
  auto peers_at = [&](std::int64_t k) -> const std::vector<int>& {
    return schedule ? schedule->steps[static_cast<std::size_t>(id - 1)][static_cast<std::size_t>(k)].peers
                    : fixed_peers;
  };

  std::mutex m;
  std::condition_variable cv;
  std::int64_t k = 0;  // tick being worked on (guarded by m)
  std::set<std::int64_t> ticks, states;
  std::int64_t finished_tick = -1;
  std::map<std::int64_t, std::set<int>> rows, poses;

  mw::SampleListener<msgs::TickInfo> tick_listener;
  tick_listener.on_sample = [&](const msgs::TickInfo& t, const fdds::SampleInfo&) {
    std::lock_guard lock(m);
    if (t.finished()) {
      finished_tick = t.tick();
    } else if (t.tick() >= k) {
      ticks.insert(t.tick());
    }
    cv.notify_all();
  };
  mw::SampleListener<msgs::UavState> state_listener;
  state_listener.on_sample = [&](const msgs::UavState& s, const fdds::SampleInfo&) {
    std::lock_guard lock(m);
    if (s.uav_id() == id && s.tick() >= k) states.insert(s.tick());
    cv.notify_all();
  };
  mw::SampleListener<msgs::TargetDistances> rows_listener;
  rows_listener.on_sample = [&](const msgs::TargetDistances& s, const fdds::SampleInfo&) {
    std::lock_guard lock(m);
    if (s.uav_id() != id && s.tick() >= k) rows[s.tick()].insert(s.uav_id());
    cv.notify_all();
  };
  mw::SampleListener<msgs::AgentStatus> status_listener;  // --status-mesh: counts nothing
  mw::SampleListener<msgs::Pose> pose_listener;
  pose_listener.on_sample = [&](const msgs::Pose& s, const fdds::SampleInfo&) {
    std::lock_guard lock(m);
    if (s.uav_id() != id && s.tick() >= k) poses[s.tick()].insert(s.uav_id());
    cv.notify_all();
  };

  const std::string who = "[bare-agent " + std::to_string(id) + "]";
  std::unique_ptr<mw::DdsNode> node;
  fdds::DataWriter *rows_writer = nullptr, *pose_writer = nullptr, *control_writer = nullptr,
                   *status_writer = nullptr;
  fdds::DataReader *tick_reader = nullptr, *state_reader = nullptr, *rows_reader = nullptr,
                   *pose_reader = nullptr;
  int pose_readers = 0, pose_writers = 0;  // remote Pose ends to match before READY
  std::unique_ptr<mw::LivelinessKeeper> keeper;
  try {
    node = std::make_unique<mw::DdsNode>("bare-agent-" + std::to_string(id), o.transport);
    rows_writer = node->make_writer(mw::TopicId::kTargetDistances, sizing);
    if (schedule != nullptr) {
      // As swarm-agent: the writer addressed to its recipients' partitions, the reader in
      // this agent's own partition (topics.hpp pose_partition).
      std::vector<std::string> partitions;
      for (int r : schedule->initial[static_cast<std::size_t>(id - 1)]) partitions.push_back(mw::pose_partition(r));
      pose_writer = node->make_partitioned_writer(mw::TopicId::kPose, sizing, partitions);
      pose_reader = node->make_partitioned_reader(mw::TopicId::kPose, sizing, &pose_listener,
                                                  {mw::pose_partition(id)});
      pose_readers = static_cast<int>(partitions.size());
      pose_writers = schedule->initial_writers_to(id);
    } else if (o.partitions) {
      // Publisher "from/<id>", subscriber "from/<peer>" for each peer; only agents with peers
      // read poses, only agents someone needs write them.
      if (pose_needed(o.fanout, n, id)) {
        pose_writer = node->make_partitioned_writer(mw::TopicId::kPose, sizing, {partition_of(id)});
      }
      if (!fixed_peers.empty()) {
        std::vector<std::string> from;
        for (int j : fixed_peers) from.push_back(partition_of(j));
        pose_reader = node->make_partitioned_reader(mw::TopicId::kPose, sizing, &pose_listener, from);
      }
      for (int j = 1; j <= n; ++j) {
        const auto pj = pose_peers(o.fanout, n, j);
        pose_readers += j != id && std::binary_search(pj.begin(), pj.end(), id) ? 1 : 0;
      }
      pose_writers = static_cast<int>(fixed_peers.size());
    } else {
      // Every Pose to every agent (each waits for its peers' only).
      if (pose_needed(o.fanout, n, id)) pose_writer = node->make_writer(mw::TopicId::kPose, sizing);
      pose_reader = node->make_reader(mw::TopicId::kPose, sizing, &pose_listener);
      for (int j = 1; j <= n; ++j) pose_writers += pose_needed(o.fanout, n, j) ? 1 : 0;
      pose_readers = n;
    }
    control_writer = node->make_writer(mw::TopicId::kControl, sizing);
    status_writer = node->make_writer(mw::TopicId::kAgentStatus, sizing);
    tick_reader = node->make_reader(mw::TopicId::kTickInfo, sizing, &tick_listener);
    state_reader = node->make_reader(mw::TopicId::kUavState, sizing, &state_listener,
                                     mw::get_uav_state_topic(node->participant(), id, sizing));
    rows_reader = node->make_reader(mw::TopicId::kTargetDistances, sizing, &rows_listener);
    if (o.status_mesh) {  // as swarm-agent (duplicate ids, owners of UAV ids)
      node->make_reader(mw::TopicId::kAgentStatus, sizing, &status_listener);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s cannot start DDS: %s\n", who.c_str(), e.what());
    return kExitFailure;
  }
  keeper = std::make_unique<mw::LivelinessKeeper>(sizing.liveliness_lease_s *
                                                  mw::kLivelinessPeriodFraction);  // as swarm-agent: Control/AgentStatus leases
  keeper->add(control_writer);
  keeper->add(status_writer);
  auto finish = [&](int code) {
    keeper.reset();
    return code;
  };
  // READY once every endpoint has matched all its peers (own endpoints included: a
  // participant's reader matches its own writers): then no tick waits for discovery.
  const bool all_matched = poll_until(o.join_timeout_s, [&] {
    return matched(tick_reader) >= 1 && matched(state_reader) >= 1 && matched(control_writer) >= 1 &&
           matched(rows_writer) >= n && matched(rows_reader) >= n &&
           (pose_writer == nullptr || matched(pose_writer) >= pose_readers) &&
           (pose_reader == nullptr || matched(pose_reader) >= pose_writers);
  });
  if (!all_matched) {
    if (g_stop.load()) return finish(kExitInterrupted);
    std::fprintf(stderr, "%s endpoints not all matched within %.1f s\n", who.c_str(), o.join_timeout_s);
    return finish(kExitFailure);
  }
  {
    msgs::AgentStatus st;
    st.uav_id(id);
    st.run_id(1);
    st.state(msgs::AGENT_READY);
    st.pid(static_cast<std::int32_t>(::getpid()));
    status_writer->write(&st);
  }

  std::unique_lock lock(m);
  // The first TickInfo may take the whole join (every agent's discovery) to come.
  double timeout = o.join_timeout_s + o.stall_timeout_s;
  auto stalled = [&](const char* what) {
    if (g_stop.load()) return finish(kExitInterrupted);
    std::fprintf(stderr, "%s tick %lld: no %s within %.1f s\n", who.c_str(), static_cast<long long>(k),
                 what, timeout);
    return finish(kExitFailure);
  };
  while (k < o.ticks) {
    if (!wait_until(lock, cv, timeout, [&] {
          return ticks.count(k) && states.count(k);
        })) {
      return stalled("TickInfo + UavState");
    }
    timeout = o.stall_timeout_s;

    msgs::TargetDistances td;
    td.uav_id(id);
    td.run_id(1);
    td.tick(k);
    td.inside_area(true);
    td.gamma_z(20.0);
    td.distances(std::vector<double>(static_cast<std::size_t>(o.targets), 1.0));
    lock.unlock();
    rows_writer->write(&td);
    lock.lock();
    if (!wait_until(lock, cv, timeout, [&] { return static_cast<int>(rows[k].size()) == n - 1; })) {
      return stalled("complete distance table");
    }
    const std::vector<int>& peers = peers_at(k);
    if (schedule != nullptr) {
      const auto& readdress =
          schedule->steps[static_cast<std::size_t>(id - 1)][static_cast<std::size_t>(k)].readdress;
      if (readdress) {
        std::vector<std::string> partitions;
        for (int r : *readdress) partitions.push_back(mw::pose_partition(r));
        lock.unlock();
        try {
          node->set_partitions(*pose_writer, partitions);
        } catch (const std::exception& e) {
          std::fprintf(stderr, "%s tick %lld: %s\n", who.c_str(), static_cast<long long>(k), e.what());
          return finish(kExitFailure);
        }
        lock.lock();
      }
    }
    // An agent writes its Pose when someone needs it: with a schedule, when it has peers
    // (peers are symmetric, as in swarm-agent).
    if (pose_writer != nullptr && (schedule == nullptr || !peers.empty())) {
      msgs::Pose pose;
      pose.uav_id(id);
      pose.run_id(1);
      pose.tick(k);
      pose.rz(20.0);
      pose.gamma_z(20.0);
      lock.unlock();
      pose_writer->write(&pose);
      lock.lock();
    }
    if (!wait_until(lock, cv, timeout, [&] {
          const auto& got = poses[k];
          return std::includes(got.begin(), got.end(), peers.begin(), peers.end());
        })) {
      return stalled("poses of every peer");
    }
    msgs::Control c;
    c.uav_id(id);
    c.run_id(1);
    c.tick(k);
    c.round(0);
    c.assigned_target(-1);
    lock.unlock();
    control_writer->write(&c);
    keeper->note_write(control_writer);
    lock.lock();
    ticks.erase(ticks.begin(), ticks.upper_bound(k));
    states.erase(states.begin(), states.upper_bound(k));
    rows.erase(rows.begin(), rows.upper_bound(k));
    poses.erase(poses.begin(), poses.upper_bound(k));
    ++k;
  }
  // Stay until the sim says the run is over: our last Pose / row may still be on its way to a
  // slower peer (a reliable sample needs its writer alive until acknowledged). Should the
  // final TickInfo not come, the run is over all the same: every tick is done.
  wait_until(lock, cv, o.stall_timeout_s, [&] { return finished_tick >= 0; });
  lock.unlock();
  return finish(g_stop.load() && finished_tick < 0 ? kExitInterrupted : kExitOk);
}

// ---- run: the sim and N agents as child processes ------------------------------------------

struct Child {
  pid_t pid = -1;
  bool running = false;
  int status = 0;
  std::string name;
};

pid_t spawn(const std::vector<std::string>& args, const std::string& log) {
  std::vector<std::string> a = args;
  std::vector<char*> argv;
  for (auto& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  // log: a file, "" = /dev/null, "-" = this process's stderr.
  const int fd = log == "-"   ? ::fcntl(STDERR_FILENO, F_DUPFD_CLOEXEC, 0)
                 : log.empty() ? ::open("/dev/null", O_WRONLY | O_CLOEXEC)
                               : ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot open " + (log.empty() ? std::string("/dev/null") : log));
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);  // no orphans should `run` die
    if (::getppid() != parent) ::_exit(127);
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(fd);
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  return pid;
}

void reap(std::vector<Child>& children) {
  for (Child& c : children) {
    if (!c.running) continue;
    const pid_t r = ::waitpid(c.pid, &c.status, WNOHANG);
    if (r == c.pid) c.running = false;
  }
}

/// SIGTERM to every running child, up to `grace_s`, then SIGKILL; reaps them all.
void stop_all(std::vector<Child>& children, double grace_s) {
  for (Child& c : children) {
    if (c.running) ::kill(c.pid, SIGTERM);
  }
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(grace_s));
  while (Clock::now() < deadline &&
         std::any_of(children.begin(), children.end(), [](const Child& c) { return c.running; })) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    reap(children);
  }
  for (Child& c : children) {
    if (!c.running) continue;
    ::kill(c.pid, SIGKILL);
    while (::waitpid(c.pid, &c.status, 0) < 0 && errno == EINTR) {
    }
    c.running = false;
  }
}

std::string describe(int status) {
  if (WIFEXITED(status)) return "exit " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return "signal " + std::to_string(WTERMSIG(status));
  return "status " + std::to_string(status);
}

int run_all(Options o) {
  std::error_code ec;
  const std::string exe = std::filesystem::read_symlink("/proc/self/exe", ec).string();
  if (ec) {
    std::fprintf(stderr, "bare_pattern: cannot find its own executable: %s\n", ec.message().c_str());
    return kExitFailure;
  }
  std::string json = o.json_file;
  bool temp_json = false;
  if (json.empty()) {
    char tmpl[] = "/tmp/bare_pattern.XXXXXX";
    const int fd = ::mkstemp(tmpl);
    if (fd < 0) {
      std::fprintf(stderr, "bare_pattern: mkstemp: %s\n", std::strerror(errno));
      return kExitFailure;
    }
    ::close(fd);
    json = tmpl;
    temp_json = true;
  }
  if (!o.log_dir.empty()) {
    std::filesystem::create_directories(o.log_dir, ec);
    if (ec) {
      std::fprintf(stderr, "bare_pattern: cannot create %s: %s\n", o.log_dir.c_str(), ec.message().c_str());
      return kExitFailure;
    }
  }
  auto log_of = [&](const std::string& name) {
    return o.log_dir.empty() ? std::string() : (std::filesystem::path(o.log_dir) / (name + ".log")).string();
  };
  // --scenario: the children replay its pose schedule, kept in the log folder or a temp file.
  bool temp_schedule = false;
  if (o.schedule) {
    if (!o.log_dir.empty()) {
      o.schedule_file = (std::filesystem::path(o.log_dir) / "pose_schedule.txt").string();
    } else {
      char tmpl[] = "/tmp/bare_pattern_schedule.XXXXXX";
      const int fd = ::mkstemp(tmpl);
      if (fd < 0) {
        std::fprintf(stderr, "bare_pattern: mkstemp: %s\n", std::strerror(errno));
        if (temp_json) std::filesystem::remove(json, ec);
        return kExitFailure;
      }
      ::close(fd);
      o.schedule_file = tmpl;
      temp_schedule = true;
    }
    std::ofstream out(o.schedule_file, std::ios::trunc);
    swarm::bench::write_pose_schedule(*o.schedule, out);
    out.close();
    if (!out) {
      std::fprintf(stderr, "bare_pattern: cannot write %s\n", o.schedule_file.c_str());
      if (temp_json) std::filesystem::remove(json, ec);
      if (temp_schedule) std::filesystem::remove(o.schedule_file, ec);
      return kExitFailure;
    }
  }
  auto remove_temps = [&] {
    if (temp_json) std::filesystem::remove(json, ec);
    if (temp_schedule) std::filesystem::remove(o.schedule_file, ec);
  };
  const auto common = common_args(o);
  std::vector<Child> children;
  children.reserve(static_cast<std::size_t>(o.n) + 1);
  int rc = kExitOk;
  try {
    std::vector<std::string> sim = {exe, "sim"};
    sim.insert(sim.end(), common.begin(), common.end());
    sim.insert(sim.end(), {"--json", json});
    // The sim's stderr: its log, or ours (its progress lines are short).
    children.push_back({spawn(sim, o.log_dir.empty() ? std::string("-") : log_of("sim")), true, 0, "sim"});
    for (int id = 1; id <= o.n; ++id) {
      std::vector<std::string> agent = {exe, "agent", "--id", std::to_string(id)};
      agent.insert(agent.end(), common.begin(), common.end());
      children.push_back({spawn(agent, log_of("agent_" + std::to_string(id))), true, 0,
                          "agent " + std::to_string(id)});
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bare_pattern: %s\n", e.what());
    stop_all(children, 2.0);
    remove_temps();
    return kExitFailure;
  }
  std::fprintf(stderr, "bare_pattern: sim (pid %d) and %d agents on domain %u, %lld ticks\n",
               children[0].pid, o.n, o.transport.domain_id, static_cast<long long>(o.ticks));
  const auto start = Clock::now();
  while (children[0].running) {
    if (g_stop.load()) {
      stop_all(children, 3.0);
      remove_temps();
      return kExitInterrupted;
    }
    if (seconds_since(start) > o.run_timeout_s) {
      std::fprintf(stderr, "bare_pattern: the sim did not finish within %.0f s: stopping\n", o.run_timeout_s);
      rc = kExitFailure;
      break;
    }
    // An agent that dies during the ticks stalls the sim, which then fails (stall timeout);
    // one that dies after the last tick (seen: Fast DDS 2.9.1 aborting while participants
    // leave) leaves the figures intact. So only the sim's outcome decides; deaths are told.
    std::vector<bool> was_running;
    for (const Child& c : children) was_running.push_back(c.running);
    reap(children);
    for (std::size_t i = 1; i < children.size(); ++i) {
      const Child& c = children[i];
      if (was_running[i] && !c.running && !(WIFEXITED(c.status) && WEXITSTATUS(c.status) == 0)) {
        std::fprintf(stderr, "bare_pattern: %s (pid %d) ended while the sim runs: %s\n", c.name.c_str(),
                     c.pid, describe(c.status).c_str());
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (rc == kExitOk) {
    // The agents leave on the final TickInfo.
    const auto deadline = Clock::now() + std::chrono::seconds(10);
    while (Clock::now() < deadline &&
           std::any_of(children.begin(), children.end(), [](const Child& c) { return c.running; })) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      reap(children);
    }
  }
  stop_all(children, 3.0);
  const bool sim_ok = WIFEXITED(children[0].status) && WEXITSTATUS(children[0].status) == 0;
  int late_failures = 0;
  for (const Child& c : children) {
    if (!(WIFEXITED(c.status) && WEXITSTATUS(c.status) == 0)) {
      std::fprintf(stderr, "bare_pattern: %s (pid %d): %s\n", c.name.c_str(), c.pid, describe(c.status).c_str());
      if (&c == &children[0] || !sim_ok) {
        rc = kExitFailure;
      } else {
        ++late_failures;
      }
    }
  }
  if (late_failures > 0 && rc == kExitOk) {
    // Every tick was done (the sim completed them all): the figures stand. Seen here: Fast DDS
    // 2.9.1 aborting in PDP::check_remote_participant_liveliness while participants leave.
    std::fprintf(stderr,
                 "bare_pattern: warning: %d agent(s) failed after the sim had completed every tick "
                 "(see their logs)\n", late_failures);
  }
  if (rc == kExitOk) {
    std::ifstream in(json);
    std::stringstream text;
    text << in.rdbuf();
    if (text.str().empty()) {
      std::fprintf(stderr, "bare_pattern: the sim wrote no result to %s\n", json.c_str());
      rc = kExitFailure;
    } else {
      std::fputs(text.str().c_str(), stdout);
    }
  }
  remove_temps();
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"bare_pattern: dds-swarm's lockstep message pattern over bare Fast DDS (no maths), "
               "loopback only"};
  app.require_subcommand(1);
  auto add_common = [&o](CLI::App* cmd) {
    cmd->add_option("--n", o.n, "Number of agents (UAV ids 1..N)")->check(CLI::Range(1, 120));
    cmd->add_option("--ticks", o.ticks, "Ticks to run (swarm-sim runs t_end/dt + 1)")
        ->check(CLI::Range(1LL, 100000000LL));
    cmd->add_option("--targets", o.targets, "Distances per TargetDistances row")->check(CLI::Range(1, 1000));
    cmd->add_option("--pose-peers", o.fanout_text,
                    "Whose poses each agent waits for: all | none | K (K nearest ids on the ring) | "
                    "grid:COLUMNS (8 lattice neighbours)");
    cmd->add_flag("--pose-partitions", o.partitions,
                  "Deliver each Pose only to the agents that need it (partitions from/<id>)");
    cmd->add_flag("--status-mesh", o.status_mesh,
                  "Every agent also reads AgentStatus, as swarm-agent does (not part of a tick; "
                  "its writers' liveliness is asserted every 0.15 s)");
    cmd->add_option("--domain", o.transport.domain_id, "DDS domain id (0..231)")->check(CLI::Range(0u, 231u));
    cmd->add_flag("--dds-shm", o.transport.shared_memory, "Add the shared-memory transport");
    cmd->add_option("--heartbeat-period", o.heartbeat_period_s,
                    "Reliable writers' heartbeat period [s] (default 0: as swarm, "
                    "heartbeat_period_for(N))")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option_function<std::string>(
           "--dds-discovery",
           [&o](const std::string& v) { o.transport.discovery = mw::parse_discovery(v); },
           "Loopback discovery: simple | server (hosted by the sim)")
        ->check(CLI::IsMember({"simple", "server"}));
    cmd->add_option("--dds-socket-buffer", o.transport.socket_buffer_bytes,
                    "UDP socket buffers [bytes] (0 = OS default)");
    cmd->add_option("--dds-max-participants", o.transport.max_participants_per_host,
                    "Participants per host probed by unicast discovery (1..120)")
        ->check(CLI::Range(1u, 120u));
    cmd->add_option("--join-timeout", o.join_timeout_s, "Seconds for every agent to be READY")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--stall-timeout", o.stall_timeout_s, "Seconds any one wait of a tick may take")
        ->check(CLI::PositiveNumber);
  };
  auto* run = app.add_subcommand("run", "Start the sim and N agents, print the sim's JSON result");
  add_common(run);
  run->add_option("--json", o.json_file, "Also keep the result in this file");
  run->add_option("--logs", o.log_dir, "Folder for sim.log and agent_<id>.log (default: none)");
  run->add_option("--timeout", o.run_timeout_s, "Seconds the whole run may take")->check(CLI::PositiveNumber);
  auto* scenario_opt = run->add_option(
      "--scenario", o.scenario,
      "Replay this scenario's lockstep pose traffic (its pose peers and Pose addressing, tick by "
      "tick, computed before the run): N, ticks and targets come from it");
  for (const char* other : {"--n", "--ticks", "--targets", "--pose-peers", "--pose-partitions"}) {
    scenario_opt->excludes(run->get_option(other));
  }
  auto* sim = app.add_subcommand("sim", "The sim process (prints or writes the JSON result)");
  add_common(sim);
  sim->add_option("--json", o.json_file, "Write the result here (default: stdout)");
  sim->add_option("--pose-schedule", o.schedule_file, "Pose schedule written by run --scenario");
  auto* agent = app.add_subcommand("agent", "One agent process");
  add_common(agent);
  agent->add_option("--id", o.id, "Agent / UAV id, 1..N")->required();
  agent->add_option("--pose-schedule", o.schedule_file, "Pose schedule written by run --scenario");
  try {
    app.parse(argc, argv);
    o.fanout = parse_fanout(o.fanout_text);
    if (*agent && (o.id < 1 || o.id > o.n)) {
      throw std::invalid_argument("--id " + std::to_string(o.id) + " is not in 1..--n (" +
                                  std::to_string(o.n) + ")");
    }
    if (!o.scenario.empty()) {
      o.schedule = swarm::bench::pose_schedule_of(swarm::load_scenario(o.scenario));
    } else if (!o.schedule_file.empty()) {
      std::ifstream in(o.schedule_file);
      if (!in) throw std::invalid_argument("--pose-schedule: cannot open " + o.schedule_file);
      o.schedule = swarm::bench::read_pose_schedule(in, o.schedule_file);
    }
    if (o.schedule) {
      if (!o.scenario.empty()) {
        o.n = o.schedule->num_uavs;
        o.ticks = o.schedule->num_ticks;
        o.targets = std::max(1, o.schedule->num_targets);
      } else if (o.schedule->num_uavs != o.n || o.schedule->num_ticks != o.ticks) {
        throw std::invalid_argument("--pose-schedule " + o.schedule_file + " is for " +
                                    std::to_string(o.schedule->num_uavs) + " agents and " +
                                    std::to_string(o.schedule->num_ticks) + " ticks, not --n " +
                                    std::to_string(o.n) + " --ticks " + std::to_string(o.ticks));
      }
      if (o.n > 120) throw std::invalid_argument("the scenario has more than 120 UAVs");
      if (*agent && (o.id < 1 || o.id > o.n)) {
        throw std::invalid_argument("--id " + std::to_string(o.id) + " is not in 1.." + std::to_string(o.n));
      }
    }
    if (o.heartbeat_period_s == 0.0) o.heartbeat_period_s = mw::heartbeat_period_for(o.n);
    if (o.fanout.kind == PoseFanout::Kind::kGrid && o.fanout.param > o.n) {
      throw std::invalid_argument("--pose-peers " + o.fanout_text + ": more columns than agents");
    }
    mw::make_participant_qos("check", o.transport);  // domain / peer range problems, now
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitBadArgs;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bare_pattern: error: %s\n", e.what());
    return kExitBadArgs;
  }
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
  if (*run) return run_all(o);
  if (*sim) return run_sim(o);
  return run_agent(o);
}
