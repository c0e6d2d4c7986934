#include "agent/swarm_agent_internal.hpp"

namespace swarm::middleware {

using namespace detail;  // NOLINT: the Impl's constants and helpers

// ---------------------------------------------------------------- the ticks

// Stop requested, sim lost (TickInfo lease) or silent: kLeave; else kProceed.
SwarmAgent::Impl::Next SwarmAgent::Impl::check_sim(std::unique_lock<std::mutex>&) {
  if (stop.load()) return leave_with(kExitInterrupted, "stopped");
  if (sim_not_alive_since &&
      Clock::now() - *sim_not_alive_since > seconds(kSimGraceLeases * run->liveliness_lease_s)) {
    log->error("lost the sim (TickInfo liveliness expired); leaving");
    return leave_with(kExitFailure, "sim lost");
  }
  // Before tick 0 the sim is silent while it waits for every agent to join (up to its
  // --join-timeout, which the launcher gives the agents too): wait at least that long.
  const double limit_s = work.k < 0 ? std::max(options.sim_timeout_s, options.join_timeout_s)
                                    : options.sim_timeout_s;
  if (Clock::now() - last_sim_activity > seconds(limit_s)) {
    log->error("heard nothing from the sim for {} s; leaving", limit_s);
    return leave_with(kExitFailure, "sim silent");
  }
  return Next::kProceed;
}

// Realtime: an own state newer than every TickInfo (that TickInfo lost or late) announces
// its tick, with the roster of the newest TickInfo (MODEL.md §9: every tick is decided).
void SwarmAgent::Impl::announce_from_state() {
  if (!newest_state || last_announced < 0) return;  // before the first TickInfo: nothing to go by
  const std::int64_t k = newest_state->tick;
  if (k <= work.k || (!ticks.empty() && ticks.rbegin()->first >= k)) return;
  ticks[k] = TickAnnouncement{k, newest_state->t, 0, last_roster, false};
  inbox->announce(k);
  ++counters.ticks_from_state;
}

// Moves on to the newest tick the sim has announced (lockstep: the next one; realtime:
// possibly skipping ticks this agent was too slow for) and forgets older ones.
void SwarmAgent::Impl::advance_tick() {
  if (run->mode == RunMode::kRealtime) announce_from_state();
  if (ticks.empty() || ticks.rbegin()->first <= work.k) return;
  const bool lockstep = run->mode == RunMode::kLockstep;
  const std::int64_t next =
      lockstep && work.k >= 0 && ticks.count(work.k + 1) ? work.k + 1 : ticks.rbegin()->first;
  work = TickWork{};
  work.k = next;
  work.started = Clock::now();
  inbox->begin_tick(next);
  ticks.erase(ticks.begin(), ticks.lower_bound(next));
  states.erase(states.begin(), states.lower_bound(next));
}

// The TickInfo of the current tick, this UAV in its roster with a round not yet answered,
// and this UAV's state of the tick. kLeave when the run is over.
SwarmAgent::Impl::Next SwarmAgent::Impl::wait_for_tick(const TickAnnouncement*& tick) {
  const auto it = work.k >= 0 ? ticks.find(work.k) : ticks.end();
  if (it == ticks.end()) return Next::kWait;
  tick = &it->second;
  if (tick->finished) return leave_with(kExitOk, "run finished");
  const bool in_roster = std::binary_search(tick->roster.begin(), tick->roster.end(), id);
  if (in_roster) inbox->joined_roster();
  if (!in_roster || tick->round <= work.done_round) return Next::kWait;
  if (!work.own_state && !take_own_state(*tick)) return Next::kWait;
  return Next::kProceed;
}

// This UAV's state of tick k. Realtime: once kStateGraceFraction of dt has passed without it
// (lost or late), the newest older state stands for it (MODEL.md §9); false: wait.
bool SwarmAgent::Impl::take_own_state(const TickAnnouncement& tick) {
  if (const auto st = states.find(work.k); st != states.end()) {
    work.own_state = st->second;
    return true;
  }
  if (run->mode != RunMode::kRealtime || !newest_state || newest_state->tick > work.k) return false;
  const auto due = work.started + seconds(kStateGraceFraction * run->scenario.params.dt);
  if (Clock::now() < due) {
    work.wake_at = due;
    return false;
  }
  UavStateSample st = *newest_state;
  st.tick = work.k;
  st.t = tick.t;
  work.own_state = st;
  ++counters.stale_states_used;
  return true;
}

// Publishes this UAV's row once per tick, then builds the table: this UAV's row and the
// tick's row of every other roster member (realtime: the newest row of each, if any).
SwarmAgent::Impl::Next SwarmAgent::Impl::exchange_rows(std::unique_lock<std::mutex>& lock,
                                                       const TickAnnouncement& tick) {
  if (!work.row_sent) {
    work.own_row = core->own_row(work.own_state->t, work.own_state->x);
    msgs::TargetDistances td =
        to_msg(run_id, RowSample{work.k, *work.own_row, body_position(work.own_state->x)});
    lock.unlock();
    distances_writer->write(&td);
    lock.lock();
    work.row_sent = true;
    return Next::kAgain;  // re-check the inbox
  }
  work.table.clear();
  work.table.reserve(tick.roster.size());
  work.use = TableUse{};
  for (int member : tick.roster) {
    if (member == id) {
      work.table.push_back(*work.own_row);
    } else if (const DistanceRow* row = age_rule->row(*inbox, work.k, member, work.use)) {
      work.table.push_back(*row);
    } else if (run->mode == RunMode::kLockstep) {
      return Next::kWait;
    } else {
      work.use.complete = false;  // realtime: out of this decision's table (MODEL.md §9)
      ++work.use.missing;
    }
  }
  return Next::kProceed;
}

// Peers are symmetric: whoever needs this pose is a peer of this UAV, so the pose goes to
// this UAV's peers, and an agent with no peers publishes none. The writer is addressed ahead
// of need: to the UAVs that may become peers within kLeadTicks and to recent peers
// (PoseRecipients), so that a new recipient is matched before it waits. Then the peers' poses
// of the tick (realtime: the newest of each, if any).
SwarmAgent::Impl::Next SwarmAgent::Impl::exchange_poses(std::unique_lock<std::mutex>& lock) {
  const Eigen::Vector3d gamma = work.own_row->gamma;
  work.peers = core->pose_peers(work.table, gamma);
  if (!work.pose_sent) {
    work.pose_sent = true;  // this tick's pose step: addressing, and the pose if anyone needs it
    if (auto changed = addressing->update(work.k, work.table, gamma)) {
      std::vector<std::string> partitions;
      partitions.reserve(changed->size());
      for (int r : *changed) partitions.push_back(pose_partition(r));
      lock.unlock();
      try {
        node->set_partitions(*pose_writer, partitions);
      } catch (const std::exception& e) {
        log->error("cannot address its pose at tick {}: {}", work.k, e.what());
        lock.lock();
        return leave_with(kExitFailure, "DDS failure");
      }
      lock.lock();
      ++counters.pose_recipient_changes;
    }
    if (!work.peers.empty()) {
      counters.poses_needed += work.peers.size();
      msgs::Pose pose = to_pose(run_id, work.k, id, work.own_state->x, gamma);
      lock.unlock();
      pose_writer->write(&pose);
      lock.lock();
      return Next::kAgain;
    }
  }
  work.neighbours.clear();
  work.neighbours.reserve(work.peers.size());
  for (int p : work.peers) {
    if (const NeighbourBody* body = age_rule->pose(*inbox, work.k, p)) {
      work.neighbours.push_back(*body);
    } else if (run->mode == RunMode::kLockstep) {
      return Next::kWait;
    }
  }
  return Next::kProceed;
}

// Emulated links (MODEL.md §10): the wire brought the tick's rows (lockstep: every roster
// member's; realtime: the newest of each) and the pose peers' poses; the filter decides what
// of them this UAV hears, and the table and neighbours become what it heard, under the age
// rule. Once per tick: a later round of the tick (a smaller roster) rebuilds from the same.
void SwarmAgent::Impl::apply_links(const TickAnnouncement& tick) {
  const std::int64_t k = work.k;
  if (!work.links_applied) {
    work.links_applied = true;
    link_filter->note_own_body(k, body_position(work.own_state->x));
    for (int member : tick.roster) {
      const RowSample* row = member == id ? nullptr : inbox->row_sample(k, member);
      if (row != nullptr) link_filter->offer_row(row->row, row->tick, row->body);
      const NeighbourBody* pose = member == id ? nullptr : inbox->pose(k, member);
      if (pose == nullptr) continue;
      const std::int64_t sent = run->mode == RunMode::kLockstep ? k : inbox->newest_pose_tick(member);
      // Lockstep: only the pose peers' poses, which every agent waits for (another that
      // happens to be here already would make the table depend on timing).
      if (run->mode == RunMode::kRealtime ||
          std::binary_search(work.peers.begin(), work.peers.end(), member)) {
        link_filter->offer_pose(*pose, sent);
      }
    }
    link_filter->begin_tick(k);
  }
  link_filter->table(k, *work.own_row, tick.roster, work.table, work.use);
  link_filter->neighbours(k, work.neighbours);
}

// Calls the policy and publishes Control(k, round).
SwarmAgent::Impl::Next SwarmAgent::Impl::decide_and_publish(std::unique_lock<std::mutex>& lock,
                                                            const TickAnnouncement& tick) {
  std::sort(work.table.begin(), work.table.end(),
            [](const DistanceRow& a, const DistanceRow& b) { return a.uav_id < b.uav_id; });
  const std::int32_t round = tick.round;
  lock.unlock();
  TickContext ctx;
  ctx.tick = work.k;
  ctx.t = work.own_state->t;
  ctx.scenario = &run->scenario;
  ctx.uav_id = id;
  ctx.state = work.own_state->x;
  ctx.table = work.table;
  ctx.neighbours = work.neighbours;
  TickOutput out;
  try {
    out = policy(ctx);
  } catch (const std::exception& e) {
    log->error("policy failed at tick {}: {}", work.k, e.what());
    lock.lock();
    return leave_with(kExitFailure, "policy failed");
  }
  ControlSample sample;
  sample.uav_id = id;
  sample.tick = work.k;
  sample.round = round;
  sample.u = out.u;
  sample.assigned_target = out.assigned_target;
  sample.assignment_digest = out.assignment_digest;
  sample.table_rows = static_cast<std::int32_t>(work.use.rows);
  sample.table_missing = static_cast<std::int32_t>(work.use.missing);
  sample.table_age_sum = static_cast<std::int32_t>(work.use.age_sum);
  sample.table_age_max = static_cast<std::int32_t>(work.use.age_max);
  if (link_filter) sample.table_assignment = out.assignment;
  msgs::Control c = to_msg(run_id, sample);
  control_writer->write(&c);
  keeper->note_write(control_writer);
  lock.lock();
  work.done_round = round;
  ++counters.ticks;
  counters.tables.add(work.use.complete, work.use.rows, work.use.age_sum, work.use.age_max);
  return Next::kProceed;
}

// One pass over the current tick: as far as the inbox allows.
SwarmAgent::Impl::Next SwarmAgent::Impl::work_on_tick(std::unique_lock<std::mutex>& lock) {
  const TickAnnouncement* tick = nullptr;
  if (const Next n = wait_for_tick(tick); n != Next::kProceed) return n;
  const TickAnnouncement current = *tick;  // the map may change while the lock is released
  if (const Next n = exchange_rows(lock, current); n != Next::kProceed) return n;
  if (const Next n = exchange_poses(lock); n != Next::kProceed) return n;
  if (link_filter) apply_links(current);
  return decide_and_publish(lock, current);
}

ExitCode SwarmAgent::Impl::fly() {
  std::unique_lock lock(m);
  while (true) {
    Next next = check_sim(lock);
    if (next == Next::kProceed) {
      advance_tick();
      next = work_on_tick(lock);
    }
    if (next == Next::kLeave) {
      lock.unlock();
      return finish(leave.code, leave.why);
    }
    if (next == Next::kWait) wait_for_news(lock);
  }
}

// Until a listener notifies, kInboxPoll passes, or the tick's wake-up time (realtime) comes.
void SwarmAgent::Impl::wait_for_news(std::unique_lock<std::mutex>& lock) {
  const auto poll = Clock::now() + kInboxPoll;
  const auto until = work.wake_at ? std::min(*work.wake_at, poll) : poll;
  work.wake_at.reset();
  cv.wait_until(lock, until);
}

}  // namespace swarm::middleware
