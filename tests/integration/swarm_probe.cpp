#include "tests/integration/swarm_probe.hpp"

#include <unistd.h>

#include <algorithm>

namespace swarm::testing {

namespace mw = swarm::middleware;
namespace msgs = swarm::msgs;
namespace fdds = eprosima::fastdds::dds;

SwarmProbe::SwarmProbe(int domain, int num_uavs, mw::RunMode mode)
    : num_uavs_(num_uavs), mode_(mode) {
  scenario_listener_.on_sample = [this](const msgs::ScenarioInfo& s, const fdds::SampleInfo&) {
    bool announce = false;
    {
      std::lock_guard lock(m_);
      run_id_ = s.run_id();
      announce = status_writer_ != nullptr && !ready_sent_;
      ready_sent_ = ready_sent_ || announce;
      cv_.notify_all();
    }
    if (announce) announce_ready();
  };
  tick_listener_.on_sample = [this](const msgs::TickInfo& t, const fdds::SampleInfo&) {
    on_tick(t);
  };
  status_listener_.on_sample = [this](const msgs::AgentStatus& st, const fdds::SampleInfo& info) {
    std::lock_guard lock(m_);
    if (st.run_id() == run_id_ && st.state() == msgs::AGENT_READY) {
      owners_[st.uav_id()] = mw::writer_participant(info);
    }
    cv_.notify_all();
  };
  control_listener_.on_liveliness = [this](const fdds::LivelinessChangedStatus& st) {
    on_control_liveliness(st);
  };
  mw::TransportOptions transport;
  transport.domain_id = static_cast<std::uint32_t>(domain);
  node_ = std::make_unique<mw::DdsNode>("swarm-test-probe", transport);
  mw::QosSizing sizing{num_uavs, mode, 8};
  sizing.liveliness_lease_s = mw::liveliness_lease_for(num_uavs);
  const mw::QosSizing single{1, mode, 8};
  node_->make_reader(mw::TopicId::kScenarioInfo, single, &scenario_listener_);
  node_->make_reader(mw::TopicId::kTickInfo, sizing, &tick_listener_);
  node_->make_reader(mw::TopicId::kAgentStatus, sizing, &status_listener_);
  node_->make_reader(mw::TopicId::kControl, sizing, &control_listener_);
}

SwarmProbe::~SwarmProbe() {
  {
    std::lock_guard lock(m_);
    stopping_ = true;
    cv_.notify_all();
  }
  if (keeper_.joinable()) keeper_.join();
  node_.reset();  // no callback runs after this
}

// Writes happen outside m_: a write may deliver to this participant's own readers (and
// their liveliness callbacks) on the writing thread.
void SwarmProbe::on_tick(const msgs::TickInfo& t) {
  AnswerRule rule;
  int uav = 0;
  std::uint64_t run_id = 0;
  {
    std::lock_guard lock(m_);
    if (t.run_id() != run_id_) return;
    if (!t.finished()) {
      max_tick_ = std::max<std::int64_t>(max_tick_, t.tick());
      tick_arrivals_.emplace(t.tick(), Clock::now());
    }
    cv_.notify_all();
    if (!rule_ || t.finished() || control_writer_ == nullptr) return;
    rule = rule_;
    uav = agent_uav_;
    run_id = run_id_;
  }
  if (std::find(t.roster().begin(), t.roster().end(), uav) == t.roster().end()) return;
  const Answer a = rule(t.tick());
  if (!a.send) return;
  msgs::Control c;
  c.uav_id(uav);
  c.run_id(run_id);
  c.tick(t.tick());
  c.round(t.round());
  c.u1(a.u[0]);
  c.u2(a.u[1]);
  c.u3(a.u[2]);
  c.assigned_target(-1);
  c.assignment_digest(0);
  control_writer_->write(&c);
  std::lock_guard lock(m_);
  ++controls_sent_;
}

void SwarmProbe::on_control_liveliness(const fdds::LivelinessChangedStatus& st) {
  if (st.not_alive_count_change <= 0) return;
  const auto who = mw::handle_participant(st.last_publication_handle);
  std::lock_guard lock(m_);
  expiries_.emplace_back(who, Clock::now());
  cv_.notify_all();
}

std::uint64_t SwarmProbe::wait_for_scenario(std::chrono::milliseconds timeout) {
  std::unique_lock lock(m_);
  cv_.wait_for(lock, timeout, [&] { return run_id_ != 0; });
  return run_id_;
}

bool SwarmProbe::wait_for_tick(std::int64_t k, std::chrono::milliseconds timeout) {
  std::unique_lock lock(m_);
  return cv_.wait_for(lock, timeout, [&] { return max_tick_ >= k; });
}

std::int64_t SwarmProbe::max_tick() {
  std::lock_guard lock(m_);
  return max_tick_;
}

std::optional<SwarmProbe::Clock::time_point> SwarmProbe::tick_arrival(std::int64_t k) {
  std::lock_guard lock(m_);
  const auto it = tick_arrivals_.find(k);
  if (it == tick_arrivals_.end()) return std::nullopt;
  return it->second;
}

std::optional<SwarmProbe::Clock::time_point> SwarmProbe::wait_for_lease_expiry(
    int uav, Clock::time_point since, std::chrono::milliseconds timeout) {
  std::unique_lock lock(m_);
  std::optional<Clock::time_point> found;
  cv_.wait_for(lock, timeout, [&] {
    const auto owner = owners_.find(uav);
    if (owner == owners_.end()) return false;
    for (const auto& [who, at] : expiries_) {
      if (who == owner->second && at >= since) {
        found = at;
        return true;
      }
    }
    return false;
  });
  return found;
}

void SwarmProbe::announce_ready() {
  msgs::AgentStatus st;
  {
    std::lock_guard lock(m_);
    st.uav_id(agent_uav_);
    st.run_id(run_id_);
  }
  st.state(msgs::AGENT_READY);
  st.pid(static_cast<std::int32_t>(::getpid()));
  st.rejected_samples(0);
  status_writer_->write(&st);
}

void SwarmProbe::act_as_agent(int uav, AnswerRule rule) {
  mw::QosSizing sizing{num_uavs_, mode_, 8};
  sizing.liveliness_lease_s = mw::liveliness_lease_for(num_uavs_);
  auto* status_writer = node_->make_writer(mw::TopicId::kAgentStatus, sizing);
  auto* control_writer = node_->make_writer(mw::TopicId::kControl, sizing);
  // Subscribed to its UAV's state as an agent is (a realtime sim starts its clock only once
  // every UAV's UavState writer has matched its agent's reader); the samples go unread.
  node_->make_reader(mw::TopicId::kUavState, sizing, nullptr,
                     mw::get_uav_state_topic(node_->participant(), uav, sizing));
  bool announce = false;
  {
    std::lock_guard lock(m_);
    agent_uav_ = uav;
    rule_ = std::move(rule);
    status_writer_ = status_writer;
    control_writer_ = control_writer;
    announce = run_id_ != 0 && !ready_sent_;
    ready_sent_ = ready_sent_ || announce;
  }
  if (announce) announce_ready();
  // MANUAL_BY_TOPIC leases: asserted well inside the 0.5 s lease, written or not.
  keeper_ = std::thread([this, status_writer, control_writer] {
    std::unique_lock lock(m_);
    while (!stopping_) {
      lock.unlock();
      control_writer->assert_liveliness();
      status_writer->assert_liveliness();
      lock.lock();
      cv_.wait_for(lock, std::chrono::milliseconds(100), [&] { return stopping_; });
    }
  });
}

std::uint64_t SwarmProbe::controls_sent() {
  std::lock_guard lock(m_);
  return controls_sent_;
}

}  // namespace swarm::testing
