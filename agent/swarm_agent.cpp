#include "agent/swarm_agent_internal.hpp"

namespace swarm::middleware {

using namespace detail;  // NOLINT: the Impl's constants and helpers

PolicyFactory stock_policy() {
  return [](const Scenario& scenario, int uav_id) -> Policy {
    auto core = std::make_shared<AgentCore>(scenario, uav_id);
    return [core](const TickContext& ctx) {
      const AgentCore::Decision d = core->decide(ctx.t, ctx.state, ctx.table, ctx.neighbours);
      const std::uint64_t digest = assignment_digest(d.assignment);
      return TickOutput{d.guidance.control.u, d.guidance.target_index, digest, d.assignment};
    };
  };
}

// ---------------------------------------------------------------- listeners

// The first ScenarioInfo of the expected run (any run without --run-id) pins its writer as
// the run's sim (agent/sim_trust.hpp); every other one is ignored (another run) or rejected.
void SwarmAgent::Impl::on_scenario(const msgs::ScenarioInfo& info, const fdds::SampleInfo& si) {
  std::lock_guard lock(m);
  const SenderKey from = sender_key(writer_participant(si));
  const bool first = !pin.pinned();
  switch (pin.offer_scenario(info.run_id(), from)) {
    case SimSource::kAccepted:
      if (!first) return;  // the pinned sim's ScenarioInfo again
      scenario_info = info;
      log->info("pinned the sim of run {:x}: participant {}{}", info.run_id(), describe(from),
                options.expected_run_id ? " (the run it was told to join)" : " (the first sim it heard)");
      cv.notify_all();
      return;
    case SimSource::kOtherRun: ++counters.other_run.scenario_info; return;
    case SimSource::kNotSim:
      ++counters.rejected_not_sim.scenario_info;
      log_rejection("ScenarioInfo", -1, -1, "not from the run's sim");
      return;
  }
}

// A sample of a sim topic is used only if it is the pinned sim's, of its run; counted apart
// otherwise (agent/sim_trust.hpp). Caller holds m.
bool SwarmAgent::Impl::from_sim(std::uint64_t run, const fdds::SampleInfo& si,
                                std::uint64_t SimTopicCounts::*count, const char* topic, int uav,
                                std::int64_t tick) {
  switch (pin.check(run, sender_key(writer_participant(si)))) {
    case SimSource::kAccepted: return true;
    case SimSource::kOtherRun: ++(counters.other_run.*count); return false;
    case SimSource::kNotSim:
      ++(counters.rejected_not_sim.*count);
      log_rejection(topic, uav, tick, "not from the run's sim");
      return false;
  }
  return false;
}

// The sim's owner table: rows and poses of UAV j only from the participant it names.
void SwarmAgent::Impl::on_run_status(const msgs::RunStatus& st, const fdds::SampleInfo& si) {
  std::lock_guard lock(m);
  if (!from_sim(st.run_id(), si, &SimTopicCounts::run_status, "RunStatus", -1, st.tick())) return;
  run_status = st;
  if (const std::size_t taken = inbox->set_owners(owners_from_msg(st)); taken > 0) {
    log->info("took {} held sample(s) of UAVs whose owner the sim named", taken);
  }
  cv.notify_all();
}

// Why a TickInfo of the sim is unusable (nullptr: it is usable): a tick outside the run, or a
// roster that is not a strictly increasing list of the scenario's UAVs.
const char* SwarmAgent::Impl::tick_refusal(const TickAnnouncement& t) const {
  if (t.tick < 0 || t.tick > last_tick) return "tick outside the run";
  const RosterCheck roster = check_roster(t.roster, known_ids);
  return roster == RosterCheck::kOk ? nullptr : to_string(roster);
}

void SwarmAgent::Impl::on_tick(const msgs::TickInfo& s, const fdds::SampleInfo& si) {
  std::lock_guard lock(m);
  if (!from_sim(s.run_id(), si, &SimTopicCounts::tick_info, "TickInfo", -1, s.tick())) return;
  const TickAnnouncement t = from_msg(s);
  if (const char* why = tick_refusal(t)) {
    ++counters.rejected_malformed;
    log_rejection("TickInfo", -1, t.tick, why);
    return;
  }
  last_sim_activity = Clock::now();
  // A TickInfo of the pinned sim is the sim alive, whatever order the lease callbacks come
  // in: after this process was stopped (SIGSTOP) the expiry could be delivered after the
  // sample that renewed the lease, and no "alive again" followed (seen once: the agent left
  // a living sim 1 s later, Faults.BriefStopIsALeaseFlapNotALoss).
  sim_not_alive_since.reset();
  ++counters.tick_infos_received;
  if (!t.finished) inbox->announce(t.tick);  // kept-early rows of that tick are due
  if (!t.finished && t.tick > last_announced) {
    last_announced = t.tick;
    last_roster = t.roster;
  }
  auto it = ticks.find(t.tick);
  if (it == ticks.end() || t.round > it->second.round || t.finished) ticks[t.tick] = t;
  while (ticks.size() > kMaxPendingTicks) ticks.erase(ticks.begin());
  cv.notify_all();
}

// A lease that expires and does not come back within kSimGraceLeases means the sim is gone.
// (A starved but living sim — 25 processes discovering each other on 2 cores — renews it.)
// Only the pinned sim's TickInfo writer counts (a stranger's writer may live or die).
void SwarmAgent::Impl::on_tick_liveliness(const fdds::LivelinessChangedStatus& st) {
  std::lock_guard lock(m);
  if (!pin.pinned() || sender_key(handle_participant(st.last_publication_handle)) != pin.sim()) return;
  const bool gone = st.not_alive_count_change > 0 ||
                    (st.alive_count_change < 0 && st.not_alive_count_change == 0);  // expired / deleted
  if (gone && !sim_not_alive_since) {
    sim_not_alive_since = Clock::now();
  } else if (st.alive_count_change > 0) {
    sim_not_alive_since.reset();
  }
  cv.notify_all();
}

void SwarmAgent::Impl::on_state(const msgs::UavState& s, const fdds::SampleInfo& si) {
  std::lock_guard lock(m);
  if (!from_sim(s.run_id(), si, &SimTopicCounts::uav_state, "UavState", s.uav_id(), s.tick())) return;
  const UavStateSample state = from_msg(s);
  if (state.uav_id != id) {
    ++counters.rejected_malformed;
    log_rejection("UavState", state.uav_id, state.tick, "another UAV's state on this agent's topic");
    return;
  }
  if (!all_finite(state.x, state.t)) {
    ++counters.rejected_nonfinite;
    log_rejection("UavState", state.uav_id, state.tick, "non-finite value");
    return;
  }
  if (state.tick < 0 || state.tick > last_tick) {
    ++counters.rejected_malformed;
    log_rejection("UavState", state.uav_id, state.tick, "tick outside the run");
    return;
  }
  last_sim_activity = Clock::now();
  ++counters.states_received;
  states[state.tick] = state;
  while (states.size() > kMaxPendingTicks) states.erase(states.begin());  // future ticks bounded
  if (!newest_state || state.tick > newest_state->tick) newest_state = state;
  cv.notify_all();
}

void SwarmAgent::Impl::on_distances(const msgs::TargetDistances& s, const fdds::SampleInfo& info) {
  std::lock_guard lock(m);
  if (s.run_id() != run_id) return;  // another run on this domain
  const GuidPrefix_t from = writer_participant(info);
  if (from == self) return;  // our own row, kept locally
  const RowSample row = from_msg(s);
  if (inbox->offer_row(row, sender_key(from)).verdict == Verdict::kAccepted) {
    age_rule->note_row(row);
    cv.notify_all();
  }
}

void SwarmAgent::Impl::on_pose(const msgs::Pose& s, const fdds::SampleInfo& info) {
  std::lock_guard lock(m);
  const GuidPrefix_t from = writer_participant(info);
  if (s.run_id() != run_id || from == self) return;
  if (inbox->offer_pose(from_msg(s), sender_key(from)).verdict == Verdict::kAccepted) {
    cv.notify_all();
  }
}

// ---------------------------------------------------------------- SwarmAgent

SwarmAgent::SwarmAgent(AgentOptions options, PolicyFactory policy_factory)
    : options_(std::move(options)), factory_(std::move(policy_factory)) {}

SwarmAgent::~SwarmAgent() {
  if (impl_ && impl_->keeper) {
    // The keeper must stop asserting before the writers go.
    impl_->keeper.reset();
  }
}

AgentStats SwarmAgent::stats() const {
  if (!impl_) return {};
  std::lock_guard lock(impl_->m);
  return impl_->stats_locked();
}

int SwarmAgent::run() {
  impl_ = std::make_unique<Impl>(options_, stop_);
  Impl& s = *impl_;
  if (auto code = s.join(factory_)) return *code;
  if (auto code = s.check_duplicate()) return *code;
  if (auto code = s.make_endpoints()) return *code;
  return s.fly();
}

}  // namespace swarm::middleware
