// One agent of bare_pattern: per tick its TargetDistances row, every other row, its Pose and
// its peers' poses, then Control — swarm-agent's messages without its computation.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <map>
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

class AgentRole {
 public:
  explicit AgentRole(const Options& o)
      : o_(o),
        id_(o.id),
        sizing_{o.n, mw::RunMode::kLockstep, 8, o.heartbeat_period_s, mw::liveliness_lease_for(o.n)},
        schedule_(o.schedule ? &*o.schedule : nullptr),
        fixed_peers_(schedule_ ? std::vector<int>{} : pose_peers(o.fanout, o.n, o.id)),
        who_("[bare-agent " + std::to_string(o.id) + "]") {}
  ~AgentRole() { keeper_.reset(); }  // before the writers go

  /// Participant and endpoints. Throws on DDS failure.
  void create_endpoints() {
    set_listeners();
    node_ = std::make_unique<mw::DdsNode>("bare-agent-" + std::to_string(id_), o_.transport);
    rows_writer_ = node_->make_writer(mw::TopicId::kTargetDistances, sizing_);
    if (schedule_ != nullptr) {
      // As swarm-agent: the writer addressed to its recipients' partitions, the reader in
      // this agent's own partition (pose_partition).
      std::vector<std::string> partitions;
      for (int r : schedule_->initial[static_cast<std::size_t>(id_ - 1)])
        partitions.push_back(mw::pose_partition(r));
      pose_writer_ = node_->make_partitioned_writer(mw::TopicId::kPose, sizing_, partitions);
      pose_reader_ = node_->make_partitioned_reader(mw::TopicId::kPose, sizing_, &pose_listener_,
                                                    {mw::pose_partition(id_)});
      pose_readers_ = static_cast<int>(partitions.size());
      pose_writers_ = schedule_->initial_writers_to(id_);
    } else {
      // Every Pose to every agent (each waits for its peers' only).
      if (pose_needed(o_.fanout, o_.n, id_)) pose_writer_ = node_->make_writer(mw::TopicId::kPose, sizing_);
      pose_reader_ = node_->make_reader(mw::TopicId::kPose, sizing_, &pose_listener_);
      for (int j = 1; j <= o_.n; ++j) pose_writers_ += pose_needed(o_.fanout, o_.n, j) ? 1 : 0;
      pose_readers_ = o_.n;
    }
    control_writer_ = node_->make_writer(mw::TopicId::kControl, sizing_);
    status_writer_ = node_->make_writer(mw::TopicId::kAgentStatus, sizing_);
    tick_reader_ = node_->make_reader(mw::TopicId::kTickInfo, sizing_, &tick_listener_);
    state_reader_ = node_->make_reader(mw::TopicId::kUavState, sizing_, &state_listener_,
                                       mw::get_uav_state_topic(node_->participant(), id_, sizing_));
    rows_reader_ = node_->make_reader(mw::TopicId::kTargetDistances, sizing_, &rows_listener_);
    if (o_.status_mesh) node_->make_reader(mw::TopicId::kAgentStatus, sizing_, &status_listener_);
    // As swarm-agent: Control and AgentStatus have liveliness leases.
    keeper_ =
        std::make_unique<mw::LivelinessKeeper>(sizing_.liveliness_lease_s * mw::kLivelinessPeriodFraction);
    keeper_->add(control_writer_);
    keeper_->add(status_writer_);
  }

  /// READY once every endpoint has matched all its peers (own endpoints included: a
  /// participant's reader matches its own writers): then no tick waits for discovery.
  int join() {
    const int n = o_.n;
    const bool all_matched = poll_until(o_.join_timeout_s, [&] {
      return matched(tick_reader_) >= 1 && matched(state_reader_) >= 1 && matched(control_writer_) >= 1 &&
             matched(rows_writer_) >= n && matched(rows_reader_) >= n &&
             (pose_writer_ == nullptr || matched(pose_writer_) >= pose_readers_) &&
             (pose_reader_ == nullptr || matched(pose_reader_) >= pose_writers_);
    });
    if (!all_matched) {
      if (g_stop.load()) return kExitInterrupted;
      std::fprintf(stderr, "%s endpoints not all matched within %.1f s\n", who_.c_str(), o_.join_timeout_s);
      return kExitFailure;
    }
    msgs::AgentStatus st;
    st.uav_id(id_);
    st.run_id(1);
    st.state(msgs::AGENT_READY);
    st.pid(static_cast<std::int32_t>(::getpid()));
    status_writer_->write(&st);
    return kExitOk;
  }

  /// Every tick, then until the sim says the run is over. Returns an exit code.
  int ticks() {
    std::unique_lock lock(m_);
    // The first TickInfo may take the whole join (every agent's discovery) to come.
    timeout_ = o_.join_timeout_s + o_.stall_timeout_s;
    while (k_ < o_.ticks) {
      if (const int rc = tick(lock); rc != kExitOk) return rc;
    }
    // Stay until the sim says the run is over: our last Pose / row may still be on its way to
    // a slower peer (a reliable sample needs its writer alive until acknowledged). Should the
    // final TickInfo not come, the run is over all the same: every tick is done.
    wait_until(lock, cv_, o_.stall_timeout_s, [&] { return finished_tick_ >= 0; });
    return g_stop.load() && finished_tick_ < 0 ? kExitInterrupted : kExitOk;
  }

 private:
  void set_listeners() {
    tick_listener_.on_sample = [this](const msgs::TickInfo& t, const fdds::SampleInfo&) {
      std::lock_guard lock(m_);
      if (t.finished()) {
        finished_tick_ = t.tick();
      } else if (t.tick() >= k_) {
        ticks_.insert(t.tick());
      }
      cv_.notify_all();
    };
    state_listener_.on_sample = [this](const msgs::UavState& s, const fdds::SampleInfo&) {
      std::lock_guard lock(m_);
      if (s.uav_id() == id_ && s.tick() >= k_) states_.insert(s.tick());
      cv_.notify_all();
    };
    rows_listener_.on_sample = [this](const msgs::TargetDistances& s, const fdds::SampleInfo&) {
      std::lock_guard lock(m_);
      if (s.uav_id() != id_ && s.tick() >= k_) rows_[s.tick()].insert(s.uav_id());
      cv_.notify_all();
    };
    pose_listener_.on_sample = [this](const msgs::Pose& s, const fdds::SampleInfo&) {
      std::lock_guard lock(m_);
      if (s.uav_id() != id_ && s.tick() >= k_) poses_[s.tick()].insert(s.uav_id());
      cv_.notify_all();
    };
  }

  int stalled(const char* what) {
    if (g_stop.load()) return kExitInterrupted;
    std::fprintf(stderr, "%s tick %lld: no %s within %.1f s\n", who_.c_str(), static_cast<long long>(k_),
                 what, timeout_);
    return kExitFailure;
  }

  /// Tick k_ (lock held on entry and exit; released around writes).
  int tick(std::unique_lock<std::mutex>& lock) {
    const std::int64_t k = k_;
    if (!wait_until(lock, cv_, timeout_, [&] { return ticks_.count(k) && states_.count(k); })) {
      return stalled("TickInfo + UavState");
    }
    timeout_ = o_.stall_timeout_s;
    msgs::TargetDistances td;
    td.uav_id(id_);
    td.run_id(1);
    td.tick(k);
    td.inside_area(true);
    td.gamma_z(20.0);
    td.distances(std::vector<double>(static_cast<std::size_t>(o_.targets), 1.0));
    lock.unlock();
    rows_writer_->write(&td);
    lock.lock();
    if (!wait_until(lock, cv_, timeout_, [&] { return static_cast<int>(rows_[k].size()) == o_.n - 1; })) {
      return stalled("complete distance table");
    }
    const std::vector<int>& peers =
        schedule_ ? schedule_->steps[static_cast<std::size_t>(id_ - 1)][static_cast<std::size_t>(k)].peers
                  : fixed_peers_;
    if (schedule_ != nullptr) {
      const auto& readdress =
          schedule_->steps[static_cast<std::size_t>(id_ - 1)][static_cast<std::size_t>(k)].readdress;
      if (readdress) {
        std::vector<std::string> partitions;
        for (int r : *readdress) partitions.push_back(mw::pose_partition(r));
        lock.unlock();
        try {
          node_->set_partitions(*pose_writer_, partitions);
        } catch (const std::exception& e) {
          std::fprintf(stderr, "%s tick %lld: %s\n", who_.c_str(), static_cast<long long>(k), e.what());
          lock.lock();
          return kExitFailure;
        }
        lock.lock();
      }
    }
    // Its Pose when someone needs it: with a schedule, when it has peers (peers are
    // symmetric, as in swarm-agent).
    if (pose_writer_ != nullptr && (schedule_ == nullptr || !peers.empty())) {
      msgs::Pose pose;
      pose.uav_id(id_);
      pose.run_id(1);
      pose.tick(k);
      pose.rz(20.0);
      pose.gamma_z(20.0);
      lock.unlock();
      pose_writer_->write(&pose);
      lock.lock();
    }
    if (!wait_until(lock, cv_, timeout_, [&] {
          const auto& got = poses_[k];
          return std::includes(got.begin(), got.end(), peers.begin(), peers.end());
        })) {
      return stalled("poses of every peer");
    }
    msgs::Control c;
    c.uav_id(id_);
    c.run_id(1);
    c.tick(k);
    c.round(0);
    c.assigned_target(-1);
    lock.unlock();
    control_writer_->write(&c);
    keeper_->note_write(control_writer_);
    lock.lock();
    ticks_.erase(ticks_.begin(), ticks_.upper_bound(k));
    states_.erase(states_.begin(), states_.upper_bound(k));
    rows_.erase(rows_.begin(), rows_.upper_bound(k));
    poses_.erase(poses_.begin(), poses_.upper_bound(k));
    ++k_;
    return kExitOk;
  }

  const Options& o_;
  const int id_;
  const mw::QosSizing sizing_;
  const PoseSchedule* schedule_;
  const std::vector<int> fixed_peers_;  // without a schedule the peers are the same every tick
  const std::string who_;
  double timeout_ = 0.0;

  std::mutex m_;
  std::condition_variable cv_;
  std::int64_t k_ = 0;  // tick being worked on (guarded by m_)
  std::set<std::int64_t> ticks_, states_;
  std::int64_t finished_tick_ = -1;
  std::map<std::int64_t, std::set<int>> rows_, poses_;

  mw::SampleListener<msgs::TickInfo> tick_listener_;
  mw::SampleListener<msgs::UavState> state_listener_;
  mw::SampleListener<msgs::TargetDistances> rows_listener_;
  mw::SampleListener<msgs::AgentStatus> status_listener_;  // --status-mesh: counts nothing
  mw::SampleListener<msgs::Pose> pose_listener_;
  std::unique_ptr<mw::DdsNode> node_;
  fdds::DataWriter *rows_writer_ = nullptr, *pose_writer_ = nullptr, *control_writer_ = nullptr,
                   *status_writer_ = nullptr;
  fdds::DataReader *tick_reader_ = nullptr, *state_reader_ = nullptr, *rows_reader_ = nullptr,
                   *pose_reader_ = nullptr;
  int pose_readers_ = 0, pose_writers_ = 0;  // remote Pose ends to match before READY
  std::unique_ptr<mw::LivelinessKeeper> keeper_;
};

}  // namespace

int run_agent(const Options& o) {
  AgentRole agent(o);
  try {
    agent.create_endpoints();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "[bare-agent %d] cannot start DDS: %s\n", o.id, e.what());
    return kExitFailure;
  }
  if (const int rc = agent.join(); rc != kExitOk) return rc;
  return agent.ticks();
}

}  // namespace swarm::bench::bare
