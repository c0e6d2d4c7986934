// The sim of bare_pattern: TickInfo + every UavState per tick, waits for every Control,
// measures as swarm-sim's summary.json "distributed" does, writes the JSON result.
#include <algorithm>
#include <cstdio>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fstream>
#include <memory>
#include <set>
#include <stdexcept>

#include "middleware/dds_node.hpp"
#include "middleware/liveliness_keeper.hpp"
#include "middleware/topics.hpp"
#include "bench/bare_pattern/bare_pattern.hpp"
#include "common/exit_code.hpp"
#include "idl/swarm_msgs.h"
#include "idl/swarm_msgsPubSubTypes.h"

namespace swarm::bench::bare {
namespace {

namespace fdds = eprosima::fastdds::dds;
namespace msgs = swarm::msgs;

/// The tick latencies [ms] and what the pose pattern amounted to, as JSON (one line).
std::string result_json(const Options& o, double join_s, double wall, std::vector<double> lat_ms) {
  const int n = o.n;
  std::sort(lat_ms.begin(), lat_ms.end());
  // The same percentile rule as swarm-sim's summary.json.
  auto pct = [&](double q) {
    return lat_ms.empty() ? 0.0
                          : lat_ms[static_cast<std::size_t>(q * static_cast<double>(lat_ms.size() - 1))];
  };
  double mean = 0.0;
  for (double v : lat_ms) mean += v;
  mean = lat_ms.empty() ? 0.0 : mean / static_cast<double>(lat_ms.size());
  // Agents that write poses, mean peers per agent and tick, poses delivered (the schedule's;
  // without one every tick alike, every Pose to every other agent).
  int pose_writers = 0;
  double mean_peers = 0.0;
  std::uint64_t pose_deliveries = 0;
  if (o.schedule) {
    for (const auto& agent : o.schedule->steps) {
      pose_writers +=
          std::any_of(agent.begin(), agent.end(), [](const PoseStep& st) { return !st.peers.empty(); });
    }
    mean_peers = o.schedule->mean_pose_peers();
    pose_deliveries = o.schedule->pose_deliveries();
  } else {
    std::size_t pose_links = 0;
    for (int id = 1; id <= n; ++id) {
      const bool writes = pose_needed(o.fanout, n, id);
      pose_writers += writes ? 1 : 0;
      pose_links += pose_peers(o.fanout, n, id).size();
      if (writes) pose_deliveries += static_cast<std::uint64_t>(n - 1) * static_cast<std::uint64_t>(o.ticks);
    }
    mean_peers = static_cast<double>(pose_links) / n;
  }
  char json[1024];
  std::snprintf(
      json, sizeof json,
      "{\"program\": \"bare_pattern\", \"agents\": %d, \"ticks\": %lld, \"targets\": %d, "
      "\"pose_peers\": \"%s\", \"status_mesh\": %s, \"pose_writers\": %d, "
      "\"mean_pose_peers\": %.3f, \"pose_deliveries\": %llu, \"domain\": %u, \"join_s\": %.4f, "
      "\"wall_s\": %.4f, \"ticks_per_s\": %.3f, \"tick_latency_ms\": {\"p50\": %.4f, \"p99\": %.4f, "
      "\"max\": %.4f, \"mean\": %.4f}}\n",
      n, o.ticks, o.targets, o.schedule ? "schedule" : o.fanout_text.c_str(),
      o.status_mesh ? "true" : "false", pose_writers, mean_peers,
      static_cast<unsigned long long>(pose_deliveries), o.transport.domain_id, join_s, wall,
      static_cast<double>(o.ticks) / wall, pct(0.5), pct(0.99), lat_ms.empty() ? 0.0 : lat_ms.back(), mean);
  std::fprintf(stderr, "[bare-sim] %lld ticks in %.2f s: %.0f ticks/s, p50 %.3f ms, p99 %.3f ms\n", o.ticks,
               wall, static_cast<double>(o.ticks) / wall, pct(0.5), pct(0.99));
  return json;
}

class SimRole {
 public:
  explicit SimRole(const Options& o)
      : o_(o), sizing_{o.n, mw::RunMode::kLockstep, 8, o.heartbeat_period_s, mw::liveliness_lease_for(o.n)} {}
  ~SimRole() { keeper_.reset(); }  // before the writers go

  /// Participant and endpoints. Throws on DDS failure.
  void create_endpoints() {
    status_listener_.on_sample = [this](const msgs::AgentStatus& s, const fdds::SampleInfo&) {
      std::lock_guard lock(m_);
      if (s.state() == msgs::AGENT_READY && s.uav_id() >= 1 && s.uav_id() <= o_.n) ready_.insert(s.uav_id());
      cv_.notify_all();
    };
    control_listener_.on_sample = [this](const msgs::Control& c, const fdds::SampleInfo&) {
      std::lock_guard lock(m_);
      if (c.tick() == current_tick_) controls_.insert(c.uav_id());
      cv_.notify_all();
    };
    mw::TransportOptions transport = o_.transport;
    transport.host_discovery_server = true;  // with --dds-discovery server, as swarm-sim
    node_ = std::make_unique<mw::DdsNode>("bare-sim", transport);
    tick_writer_ = node_->make_writer(mw::TopicId::kTickInfo, sizing_);
    for (int id = 1; id <= o_.n; ++id) {
      state_writers_.push_back(node_->make_writer(
          mw::TopicId::kUavState, sizing_, mw::get_uav_state_topic(node_->participant(), id, sizing_)));
    }
    status_reader_ = node_->make_reader(mw::TopicId::kAgentStatus, sizing_, &status_listener_);
    control_reader_ = node_->make_reader(mw::TopicId::kControl, sizing_, &control_listener_);
    // As swarm-sim: TickInfo has a liveliness lease.
    keeper_ =
        std::make_unique<mw::LivelinessKeeper>(sizing_.liveliness_lease_s * mw::kLivelinessPeriodFraction);
    keeper_->add(tick_writer_);
  }

  /// Every agent READY and every endpoint of the sim matched. Returns an exit code.
  int join() {
    const auto join_start = Clock::now();
    {
      std::unique_lock lock(m_);
      if (!wait_until(lock, cv_, o_.join_timeout_s,
                      [&] { return static_cast<int>(ready_.size()) == o_.n; })) {
        if (g_stop.load()) return kExitInterrupted;
        std::fprintf(stderr, "[bare-sim] only %zu of %d agents READY within %.1f s\n", ready_.size(), o_.n,
                     o_.join_timeout_s);
        return kExitFailure;
      }
    }
    // READY means an agent has matched all its endpoints; the sim's side of them as well:
    const int n = o_.n;
    const bool all_matched = poll_until(o_.join_timeout_s - seconds_since(join_start), [&] {
      if (matched(tick_writer_) < n || matched(control_reader_) < n || matched(status_reader_) < n)
        return false;
      return std::all_of(state_writers_.begin(), state_writers_.end(),
                         [](fdds::DataWriter* w) { return matched(w) >= 1; });
    });
    if (!all_matched) {
      if (g_stop.load()) return kExitInterrupted;
      std::fprintf(stderr, "[bare-sim] the sim's endpoints did not all match within %.1f s\n",
                   o_.join_timeout_s);
      return kExitFailure;
    }
    join_s_ = seconds_since(join_start);
    std::fprintf(stderr, "[bare-sim] all %d agents READY and every endpoint matched in %.2f s\n", n, join_s_);
    return kExitOk;
  }

  /// The ticks; then the final TickInfo. Returns an exit code.
  int ticks() {
    std::vector<int> roster;
    for (int id = 1; id <= o_.n; ++id) roster.push_back(id);
    lat_ms_.reserve(static_cast<std::size_t>(o_.ticks));
    const auto run_start = Clock::now();
    for (std::int64_t k = 0; k < o_.ticks; ++k) {
      const auto tick_start = Clock::now();
      {
        std::lock_guard lock(m_);
        current_tick_ = k;
        controls_.clear();
      }
      write_tick(k, roster, false);
      for (int id = 1; id <= o_.n; ++id) {
        msgs::UavState st;
        st.uav_id(id);
        st.run_id(1);
        st.tick(k);
        st.t(static_cast<double>(k) * 0.01);
        st.rz(20.0);
        st.status(msgs::ACTIVE);
        state_writers_[static_cast<std::size_t>(id - 1)]->write(&st);
      }
      std::unique_lock lock(m_);
      if (!wait_until(lock, cv_, o_.stall_timeout_s,
                      [&] { return static_cast<int>(controls_.size()) == o_.n; })) {
        if (g_stop.load()) return kExitInterrupted;
        std::fprintf(stderr, "[bare-sim] tick %lld stalled %.1f s with %zu of %d controls\n",
                     static_cast<long long>(k), o_.stall_timeout_s, controls_.size(), o_.n);
        return kExitFailure;
      }
      lat_ms_.push_back(seconds_since(tick_start) * 1e3);
    }
    wall_s_ = seconds_since(run_start);
    write_tick(o_.ticks, {}, true);
    return kExitOk;
  }

  /// The JSON result to --json or stdout; then the agents get time to read the final TickInfo.
  int report() {
    const std::string json = result_json(o_, join_s_, wall_s_, lat_ms_);
    if (o_.json_file.empty()) {
      std::fputs(json.c_str(), stdout);
      std::fflush(stdout);
    } else {
      std::ofstream out(o_.json_file, std::ios::trunc);
      out << json;
      if (!out) {
        std::fprintf(stderr, "[bare-sim] cannot write %s\n", o_.json_file.c_str());
        return kExitFailure;
      }
    }
    // As swarm-sim (after the timing, so it costs the figures nothing).
    tick_writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5.0));
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    return kExitOk;
  }

 private:
  void write_tick(std::int64_t k, const std::vector<int>& roster, bool finished) {
    msgs::TickInfo t;
    t.run_id(1);
    t.tick(k);
    t.t(static_cast<double>(k) * 0.01);
    t.round(0);
    t.roster(roster);
    t.finished(finished);
    tick_writer_->write(&t);
    if (!finished) keeper_->note_write(tick_writer_);
  }

  const Options& o_;
  const mw::QosSizing sizing_;
  std::mutex m_;
  std::condition_variable cv_;
  std::set<int> ready_;
  std::set<int> controls_;  // uav ids of Control(current_tick_)
  std::int64_t current_tick_ = -1;
  mw::SampleListener<msgs::AgentStatus> status_listener_;
  mw::SampleListener<msgs::Control> control_listener_;
  std::unique_ptr<mw::DdsNode> node_;
  fdds::DataWriter* tick_writer_ = nullptr;
  std::vector<fdds::DataWriter*> state_writers_;
  fdds::DataReader *status_reader_ = nullptr, *control_reader_ = nullptr;
  std::unique_ptr<mw::LivelinessKeeper> keeper_;
  double join_s_ = 0.0, wall_s_ = 0.0;
  std::vector<double> lat_ms_;
};

}  // namespace

int run_sim(const Options& o) {
  SimRole sim(o);
  try {
    sim.create_endpoints();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "[bare-sim] cannot start DDS: %s\n", e.what());
    return kExitFailure;
  }
  if (const int rc = sim.join(); rc != kExitOk) return rc;
  if (const int rc = sim.ticks(); rc != kExitOk) return rc;
  return sim.report();
}

}  // namespace swarm::bench::bare
