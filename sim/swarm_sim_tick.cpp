#include "sim/swarm_sim_internal.hpp"

namespace swarm::middleware {

using namespace detail;  // NOLINT: the Impl's constants and helpers

// ---------------------------------------------------------------- a tick

void SwarmSimApp::Impl::pace(std::int64_t k) const {
  if (options.mode == RunMode::kRealtime) {
    // Realtime: tick k starts at wall time k dt after the start, whatever the agents do.
    std::this_thread::sleep_until(after(run_start, static_cast<double>(k) * scenario.params.dt));
  } else if (options.max_rate > 0.0) {
    // Paced lockstep (--max-rate): the same ticks, no sooner than k / rate after tick 0.
    std::this_thread::sleep_until(after(run_start, static_cast<double>(k) / options.max_rate));
  }
}

// The one path for losses: pending losses freeze their (active) vehicles. Returns the ids
// frozen now. Caller holds m.
std::vector<int> SwarmSimApp::Impl::apply_losses(std::int64_t k) {
  log_seat_events(seats->confirm_losses(Clock::now()));
  std::vector<int> lost;
  for (std::size_t i : seats->take_losses()) {
    PlantVehicle& v = plant->vehicles()[i];
    if (v.status != VehicleStatus::kActive) continue;
    v.status = VehicleStatus::kLost;
    stats.losses.push_back({v.id, k, plant->time(), seats->silent_s(i, Clock::now())});
    lost.push_back(v.id);
  }
  return lost;
}

// Opens tick k: losses and rejoins noticed since the last tick; returns the roster.
std::vector<int> SwarmSimApp::Impl::begin_tick(std::int64_t k) {
  std::lock_guard lock(m);
  current_tick = k;
  current_round = 0;
  controls.clear();
  apply_losses(k);
  for (std::size_t i : seats->take_rejoins()) {
    PlantVehicle& v = plant->vehicles()[i];
    if (v.status != VehicleStatus::kLost) continue;
    v.status = VehicleStatus::kActive;
    log->info("agent {} rejoined at tick {}", v.id, k);
  }
  std::vector<int> roster;
  for (std::size_t i = 0; i < seats->size(); ++i) {
    const PlantVehicle& v = plant->vehicles()[i];
    if (v.status == VehicleStatus::kActive && seats->ready(i)) roster.push_back(v.id);
  }
  return roster;
}

void SwarmSimApp::Impl::publish_tick(std::int64_t k, std::int32_t round,
                                     const std::vector<int>& roster, bool finished) {
  msgs::TickInfo t = to_msg(
      run_id, TickAnnouncement{k, static_cast<double>(k) * scenario.params.dt, round, roster, finished});
  tick_writer->write(&t);
  keeper->note_write(tick_writer);
}

void SwarmSimApp::Impl::publish_states(std::int64_t k) {
  for (std::size_t i = 0; i < plant->vehicles().size(); ++i) {
    const PlantVehicle& v = plant->vehicles()[i];
    msgs::UavState st = to_msg(run_id, UavStateSample{v.id, k, plant->time(), v.x, v.status});
    state_writers[i]->write(&st);
  }
}

// Lockstep: every roster member's Control of the tick's current round. An agent lost during
// the tick shrinks the roster and the tick runs again (next round). Throws when the tick
// stalls. Caller holds `lock`.
void SwarmSimApp::Impl::collect_lockstep(std::unique_lock<std::mutex>& lock, std::int64_t k,
                                         std::vector<int>& roster) {
  auto last_change = Clock::now();
  // Tick 0 also waits for the agents to match EACH OTHER (their rows of tick 0): discovery
  // that is still going on after every agent matched the sim — minutes for 100 participants
  // on 2 cores — so it gets the join timeout if that is longer.
  const double stall_limit_s =
      k == 0 ? std::max(options.stall_timeout_s, options.join_timeout_s) : options.stall_timeout_s;
  while (!stop.load()) {
    const std::vector<int> lost = apply_losses(k);
    if (!lost.empty()) {
      for (int id : lost) roster.erase(std::remove(roster.begin(), roster.end(), id), roster.end());
      ++stats.rounds_repeated;
      current_round += 1;
      controls.clear();
      lock.unlock();
      publish_status(msgs::RUN_RUNNING, k);
      publish_tick(k, current_round, roster, false);
      lock.lock();
      last_change = Clock::now();
      continue;
    }
    if (roster_complete(roster)) return;
    if (seconds_since(last_change) > stall_limit_s) {
      std::string waiting;
      for (int id : roster) {
        if (!controls.count(id)) waiting += " " + std::to_string(id);
      }
      throw std::runtime_error("tick " + std::to_string(k) + " stalled for " +
                               std::to_string(stall_limit_s) + " s waiting for agents" + waiting);
    }
    cv.wait_for(lock, std::chrono::milliseconds(20));
  }
}

// Realtime: the tick closes on the wall clock, whatever has arrived. Caller holds `lock`.
void SwarmSimApp::Impl::collect_realtime(std::unique_lock<std::mutex>& lock, std::int64_t k,
                                         const std::vector<int>& roster) {
  const auto deadline = after(run_start, static_cast<double>(k + 1) * scenario.params.dt);
  while (!stop.load() && Clock::now() < deadline) {
    if (roster_complete(roster)) break;
    cv.wait_until(lock, deadline);
  }
}

std::map<int, ControlSample> SwarmSimApp::Impl::collect_controls(std::int64_t k,
                                                                 std::vector<int>& roster) {
  std::unique_lock lock(m);
  if (options.mode == RunMode::kLockstep) {
    collect_lockstep(lock, k, roster);
  } else {
    collect_realtime(lock, k, roster);
  }
  return controls;
}

// Records the tick with the controls received and checks them against the central
// assignment. Returns the plant's inputs: the control received, or none (realtime: late or
// lost), for which the plant applies its failsafe (MODEL.md §8) — the record shows that.
std::vector<std::optional<InputVector>> SwarmSimApp::Impl::record_tick(
    const std::map<int, ControlSample>& got) {
  // The decentralized assignment must equal what the sim computes centrally — with ideal
  // links. Under emulated links agents decide on what they heard: summary.json "links".
  const Assignment& central = guidance->assign_active(*plant, record);
  const std::uint64_t central_digest = assignment_digest(central);
  bool mismatch = false;
  std::shared_ptr<LinkTick> link_tick = start_link_tick(central);
  active_ids.clear();
  for (const PlantVehicle& v : plant->vehicles()) {
    if (v.status == VehicleStatus::kActive) active_ids.push_back(v.id);  // plant order: by id
  }
  std::vector<std::optional<InputVector>> inputs(plant->vehicles().size());
  for (std::size_t i = 0; i < plant->vehicles().size(); ++i) {
    const PlantVehicle& v = plant->vehicles()[i];
    if (v.status != VehicleStatus::kActive) continue;
    if (const auto c = got.find(v.id); c != got.end()) {
      inputs[i] = c->second.u;
      held_target[i] = c->second.assigned_target;
      if (!link_tick) {
        mismatch = mismatch || c->second.assignment_digest != central_digest ||
                   c->second.assigned_target != central.target_of(v.id);
      }
      note_table(c->second, link_tick.get());
    } else {
      ++missed[i];  // realtime: late or missing; the vehicle flies on its last target's law
    }
    UavTickRecord& r = record.uavs[i];
    r.u = plant->control_for(i, inputs[i]);
    r.target_index = held_target[i];
    r.ref = reference_for(guidance->field(), held_target[i], v.altitude_cmd).R;
  }
  stats.assignment_mismatch_ticks += mismatch;
  record.links = std::move(link_tick);
  recorder->record(record);
  return inputs;
}

// Under emulated links: the tick's LinkTick (its decisions follow), else null.
std::shared_ptr<LinkTick> SwarmSimApp::Impl::start_link_tick(const Assignment& reference) {
  if (!scenario.links) return nullptr;
  auto tick = std::make_shared<LinkTick>();
  tick->k = record.k;
  tick->t = record.t;
  tick->reference = reference;
  tick->num_targets = static_cast<int>(scenario.targets.size());
  return tick;
}

// The table an applied control was decided on (sim/link_reports: a negative count from a
// broken agent counts as 0 — it is a report, not an input of the plant), into
// distributed.tables; under emulated links also a decision of the tick.
void SwarmSimApp::Impl::note_table(const ControlSample& c, LinkTick* tick) {
  const ReportedTable reported{c.uav_id, c.assigned_target, c.table_assignment, c.table_rows,
                               c.table_missing, c.table_age_sum, c.table_age_max};
  LinkDecision d = to_decision(reported, active_ids);
  stats.tables.add(d.complete, d.rows_used, d.age_sum, d.age_max);
  if (tick) tick->decisions.push_back(std::move(d));  // plant order is id order: sorted by uav id
}

void SwarmSimApp::Impl::report_progress(std::int64_t k) {
  const std::int64_t steps = scenario.params.num_steps();
  if ((options.quiet && !progress->enabled()) || (seconds_since(last_progress) < 1.0 && k != steps)) return;
  last_progress = Clock::now();
  const double wall = seconds_since(run_start);
  const double rate = wall > 0 ? static_cast<double>(k + 1) / wall : 0.0;
  progress->tick(k + 1, steps + 1, plant->time(), scenario.params.t_end, rate);
  if (options.quiet) return;
  std::fprintf(stderr, "[swarm-sim] t = %.2f / %.2f s, tick %lld / %lld, %.0f ticks/s\n", plant->time(),
               scenario.params.t_end, static_cast<long long>(k + 1), static_cast<long long>(steps + 1), rate);
}

// Ticks 0 .. num_steps; then the last TickInfo (finished).
ExitCode SwarmSimApp::Impl::run_ticks() {
  const std::int64_t steps = scenario.params.num_steps();
  plant.emplace(scenario);
  guidance.emplace(scenario);
  held_target.assign(scenario.uavs.size(), kCentroid);
  missed.assign(scenario.uavs.size(), 0);
  run_start = last_progress = Clock::now();
  try {
    for (std::int64_t k = 0; k <= steps; ++k) {
      if (stop.load()) {
        log->warn("interrupted at tick {}: no outputs written", k);
        return kExitInterrupted;
      }
      pace(k);
      const auto tick_start = Clock::now();
      std::vector<int> roster = begin_tick(k);
      publish_status(msgs::RUN_RUNNING, k);
      publish_tick(k, 0, roster, false);
      publish_states(k);
      const std::map<int, ControlSample> got = collect_controls(k, roster);
      if (stop.load()) continue;  // handled at the top of the loop
      const std::vector<std::optional<InputVector>> inputs = record_tick(got);
      telemetry->offer(record, k == steps);
      stats.tick_latency_ms.push(seconds_since(tick_start) * 1e3);
      if (k < steps) plant->step(inputs);
      report_progress(k);
    }
  } catch (const std::exception& e) {
    log->error("run failed: {}", e.what());
    publish_status(msgs::RUN_FINISHED, plant->tick());
    publish_tick(plant->tick(), 0, {}, true);
    return kExitFailure;
  }
  if (stop.load()) return kExitInterrupted;
  publish_status(msgs::RUN_FINISHED, steps + 1);
  publish_tick(steps + 1, 0, {}, true);
  return kExitOk;
}

}  // namespace swarm::middleware
