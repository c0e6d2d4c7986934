#include "sim/swarm_sim_app.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <random>
#include <set>
#include <thread>
#include <utility>

#include "allocator/assignment_digest.hpp"
#include "middleware/dds_node.hpp"
#include "middleware/liveliness_keeper.hpp"
#include "common/scenario_yaml.hpp"
#include "idl/swarm_msgs.h"
#include "idl/swarm_msgsPubSubTypes.h"
#include "sim/plant.hpp"
#include "sim/progress.hpp"
#include "sim/run_outputs.hpp"

namespace swarm::middleware {

namespace fdds = eprosima::fastdds::dds;
namespace msgs = swarm::msgs;
using Clock = std::chrono::steady_clock;
using eprosima::fastrtps::rtps::GuidPrefix_t;

namespace {

msgs::VehicleStatus to_wire(VehicleStatus s) {
  switch (s) {
    case VehicleStatus::kActive: return msgs::ACTIVE;
    case VehicleStatus::kFaultMinAltitude: return msgs::FAULT_MIN_ALTITUDE;
    case VehicleStatus::kLost: return msgs::LOST;
    case VehicleStatus::kFaultDiverged: return msgs::FAULT_DIVERGED;
  }
  return msgs::LOST;
}

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// An agent whose Control liveliness lease expired is lost only if the lease has not come
// back kLossConfirmFraction x lease after. Why: on a starved host (measured at load average
// 20-50 on 2 cores) the sim's timer noticed expiries 20-320 ms before its receive thread got
// to the pending assertions ("lost", then "alive again"), and each such false loss changes
// the run. With the 0.5 s lease of swarms <= 15 UAVs a dead agent is lost 0.5 + 0.3 = 0.8 s
// after its last assertion at most (0.65 s at least), inside the 1 s bound for
// reassigning its target; larger swarms have longer leases (liveliness_lease_for).
constexpr double kLossConfirmFraction = 0.6;

}  // namespace

struct SwarmSimApp::Impl {
  std::mutex m;
  std::condition_variable cv;
  std::uint64_t run_id = 0;
  const Scenario* scenario = nullptr;
  std::map<int, std::size_t> index_of;  // uav id -> plant index
  std::size_t num_targets = 0;

  // Agents (guarded by m).
  struct AgentSeat {
    bool ready = false;            // a READY agent owns this UAV
    GuidPrefix_t owner;            // its participant
    bool lost_pending = false;     // owner vanished; the main loop applies it
    bool rejoin_pending = false;   // a new owner is READY for a lost vehicle
    bool lost_by_lease = false;    // lost because its Control lease expired
    // Its Control lease expired at this time and has not come back: lost once this is
    // loss_confirm_s old (confirm_lease_losses).
    std::optional<Clock::time_point> lease_expired_at;
    Clock::time_point last_control = Clock::now();
  };
  std::vector<AgentSeat> seats;
  std::map<int, msgs::Control> controls;  // uav id -> Control of the current tick/round
  std::int64_t current_tick = 0;
  std::int32_t current_round = 0;
  std::uint64_t rejected_nonfinite = 0, rejected_unknown_id = 0, rejected_stale = 0,
                rejected_future = 0, rejected_not_owner = 0, rejected_malformed = 0;
  std::uint64_t late_controls = 0;
  double loss_confirm_s = kLossConfirmFraction * kLivelinessLeaseS;  // [s]
  std::uint64_t lease_flaps = 0;  // lease expiries that came back within loss_confirm_s

  SampleListener<msgs::Control> control_listener;
  SampleListener<msgs::AgentStatus> status_listener;
  std::unique_ptr<DdsNode> node;
  std::unique_ptr<LivelinessKeeper> keeper;
  std::unique_ptr<ProgressReporter> progress;  // --progress-fd (a no-op without)

  /// A warning to the log and to the progress descriptor.
  template <class... Args>
  void warn(fmt::format_string<Args...> format, Args&&... args) {
    const std::string message = fmt::format(format, std::forward<Args>(args)...);
    spdlog::warn("[swarm-sim] {}", message);
    progress->warning(message);
  }

  void on_status(const msgs::AgentStatus& st, const fdds::SampleInfo& info) {
    std::lock_guard lock(m);
    if (st.run_id() != run_id) return;
    const auto it = index_of.find(st.uav_id());
    if (it == index_of.end()) {
      ++rejected_unknown_id;
      return;
    }
    AgentSeat& seat = seats[it->second];
    const GuidPrefix_t who = writer_participant(info);
    if (st.state() == msgs::AGENT_READY) {
      if (!seat.ready) {
        const bool was_owned = seat.owner != GuidPrefix_t();
        seat.ready = true;
        seat.lost_by_lease = false;
        seat.lease_expired_at.reset();
        seat.owner = who;
        seat.rejoin_pending = was_owned;
        seat.last_control = Clock::now();
        spdlog::info("[swarm-sim] agent {} ready (pid {})", st.uav_id(), st.pid());
        progress->joined(st.uav_id(), st.pid());
      } else if (who != seat.owner) {
        ++rejected_not_owner;  // a second agent claiming a live UAV; it refuses itself too
      }
    } else if (st.state() == msgs::AGENT_LEAVING && seat.ready && who == seat.owner) {
      seat.ready = false;
      seat.lost_pending = true;
      warn("agent {} is leaving", st.uav_id());
    }
    cv.notify_all();
  }

  void on_control_liveliness(const fdds::LivelinessChangedStatus& st) {
    const GuidPrefix_t who = handle_participant(st.last_publication_handle);
    std::lock_guard lock(m);
    for (std::size_t i = 0; i < seats.size(); ++i) {
      if (seats[i].owner != who) continue;
      if (st.not_alive_count_change > 0 && seats[i].ready) {
        if (!seats[i].lease_expired_at) seats[i].lease_expired_at = Clock::now();
      } else if (st.alive_count_change > 0 && seats[i].lease_expired_at) {
        // Back before the loss was confirmed: a starved process, not a dead one.
        seats[i].lease_expired_at.reset();
        ++lease_flaps;
        spdlog::info("[swarm-sim] agent {}: liveliness lease expired and came back within {} s",
                     scenario->uavs[i].id, loss_confirm_s);
      } else if (st.alive_count_change > 0 && !seats[i].ready && seats[i].lost_by_lease) {
        // Its lease came back: the agent was starved, not dead. It takes part again from
        // the next tick, like a rejoining agent.
        seats[i].ready = true;
        seats[i].lost_by_lease = false;
        // Not yet applied by the main loop: as if it never happened. Applied: rejoin.
        seats[i].rejoin_pending = !seats[i].lost_pending;
        seats[i].lost_pending = false;
        warn("agent {} alive again", scenario->uavs[i].id);
      }
    }
    cv.notify_all();
  }

  // Turns Control lease expiries older than loss_confirm_s into losses. Caller holds m.
  void confirm_lease_losses() {
    for (std::size_t i = 0; i < seats.size(); ++i) {
      AgentSeat& seat = seats[i];
      if (!seat.lease_expired_at || seconds_since(*seat.lease_expired_at) < loss_confirm_s) {
        continue;
      }
      seat.lease_expired_at.reset();
      if (!seat.ready) continue;
      seat.ready = false;
      seat.lost_pending = true;
      seat.lost_by_lease = true;
      warn("agent {} lost (liveliness expired)", scenario->uavs[i].id);
    }
  }

  void on_control(const msgs::Control& c, const fdds::SampleInfo& info) {
    std::lock_guard lock(m);
    if (c.run_id() != run_id) return;
    // Content first, then who sent it: every kind of bad sample is counted as what it is.
    const auto it = index_of.find(c.uav_id());
    if (it == index_of.end()) {
      ++rejected_unknown_id;
      return;
    }
    if (!std::isfinite(c.u1()) || !std::isfinite(c.u2()) || !std::isfinite(c.u3())) {
      ++rejected_nonfinite;
      return;
    }
    if (c.assigned_target() < -1 || c.assigned_target() >= static_cast<int>(num_targets)) {
      ++rejected_malformed;
      return;
    }
    if (c.tick() > current_tick || (c.tick() == current_tick && c.round() > current_round)) {
      ++rejected_future;
      return;
    }
    AgentSeat& seat = seats[it->second];
    if (!seat.ready || writer_participant(info) != seat.owner) {
      ++rejected_not_owner;
      return;
    }
    seat.last_control = Clock::now();
    if (c.tick() < current_tick || c.round() < current_round) {
      ++late_controls;  // an answer to a tick or round already closed
      return;
    }
    controls[c.uav_id()] = c;
    cv.notify_all();
  }
};

SwarmSimApp::SwarmSimApp(SimOptions options) : options_(std::move(options)) {}
SwarmSimApp::~SwarmSimApp() {
  if (impl_) impl_->keeper.reset();
}

int SwarmSimApp::run() {
  Scenario scenario;
  try {
    scenario = load_scenario(options_.scenario.empty() ? kDefaultScenario : options_.scenario,
                             options_.sets);
  } catch (const ScenarioError& e) {
    spdlog::error("{}", e.what());
    return kSimBadInput;
  }
  impl_ = std::make_unique<Impl>();
  Impl& s = *impl_;
  s.progress = std::make_unique<ProgressReporter>(std::exchange(options_.progress_fd, -1));
  s.scenario = &scenario;
  s.num_targets = scenario.targets.size();
  for (std::size_t i = 0; i < scenario.uavs.size(); ++i) s.index_of[scenario.uavs[i].id] = i;
  s.seats.resize(scenario.uavs.size());
  s.run_id = std::random_device{}() * 0x100000001ull ^ static_cast<std::uint64_t>(
                 Clock::now().time_since_epoch().count());
  const int n = static_cast<int>(scenario.uavs.size());
  const double lease_s = liveliness_lease_for(n);
  QosSizing sizing{n, options_.mode, 8};
  sizing.liveliness_lease_s = lease_s;
  s.loss_confirm_s = kLossConfirmFraction * lease_s;
  const std::filesystem::path out = options_.out_dir.empty()
                                        ? std::filesystem::path("out") / scenario.name
                                        : std::filesystem::path(options_.out_dir);

  fdds::DataWriter *scenario_writer = nullptr, *run_status_writer = nullptr,
                   *tick_writer = nullptr;
  std::vector<fdds::DataWriter*> state_writers;  // one per UAV, on swarm/uav_state/<id>
  try {
    TransportOptions transport = options_.transport;
    transport.host_discovery_server = true;  // the sim hosts it when discovery is kServer
    s.node = std::make_unique<DdsNode>("swarm-sim", transport);
    s.status_listener.on_sample = [&s](const msgs::AgentStatus& st, const fdds::SampleInfo& i) {
      s.on_status(st, i);
    };
    s.control_listener.on_sample = [&s](const msgs::Control& c, const fdds::SampleInfo& i) {
      s.on_control(c, i);
    };
    s.control_listener.on_liveliness = [&s](const fdds::LivelinessChangedStatus& st) {
      s.on_control_liveliness(st);
    };
    scenario_writer = s.node->make_writer(TopicId::kScenarioInfo, QosSizing{1, options_.mode, 8});
    run_status_writer = s.node->make_writer(TopicId::kRunStatus, QosSizing{1, options_.mode, 8});
    tick_writer = s.node->make_writer(TopicId::kTickInfo, sizing);
    for (const UavSpec& u : scenario.uavs) {
      state_writers.push_back(s.node->make_writer(
          TopicId::kUavState, sizing, get_uav_state_topic(s.node->participant(), u.id, sizing)));
    }
    s.node->make_reader(TopicId::kAgentStatus, sizing, &s.status_listener);
    s.node->make_reader(TopicId::kControl, sizing, &s.control_listener);
  } catch (const std::exception& e) {
    spdlog::error("[swarm-sim] cannot start DDS: {}", e.what());
    return kSimFailure;
  }
  s.keeper = std::make_unique<LivelinessKeeper>(lease_s * kLivelinessPeriodFraction);
  s.keeper->add(tick_writer);

  std::unique_ptr<RunRecorder> recorder;
  try {
    recorder = std::make_unique<RunRecorder>(scenario, out, options_.every);
  } catch (const std::exception& e) {
    spdlog::error("[swarm-sim] {}", e.what());
    return kSimFailure;
  }

  msgs::ScenarioInfo info;
  info.run_id(s.run_id);
  info.name(scenario.name);
  info.scenario_yaml(scenario_to_yaml(scenario));
  info.mode(std::string(to_string(options_.mode)));
  info.num_uavs(n);
  info.liveliness_lease_s(lease_s);
  scenario_writer->write(&info);
  // RunStatus: the phase and the UAVs with a live agent, written whenever either changes
  // (idl/swarm_msgs.idl), so that a joiner can tell whether its id is taken.
  msgs::RunStatus status;
  status.run_id(s.run_id);
  bool status_written = false;
  auto publish_status = [&](msgs::RunPhase phase, std::int64_t k) {
    std::vector<std::int32_t> live;
    {
      std::lock_guard lock(s.m);
      for (std::size_t i = 0; i < s.seats.size(); ++i) {
        if (s.seats[i].ready) live.push_back(scenario.uavs[i].id);
      }
    }
    std::sort(live.begin(), live.end());
    if (status_written && phase == status.phase() && live == status.live_uavs()) return;
    status.phase(phase);
    status.tick(k);
    status.live_uavs(std::move(live));
    run_status_writer->write(&status);
    status_written = true;
  };
  publish_status(msgs::RUN_GATHERING, -1);
  spdlog::info("[swarm-sim] run {:x}: scenario {} ({} UAVs), {} mode, domain {} ({})", s.run_id,
               scenario.name, n, to_string(options_.mode), options_.transport.domain_id,
               describe(options_.transport));
  s.progress->started(scenario.name, n, scenario.params.num_steps() + 1, to_string(options_.mode),
                      static_cast<int>(options_.transport.domain_id));
  if (auto warning = ephemeral_port_warning(options_.transport)) s.warn("{}", *warning);

  // Every agent must join before tick 0.
  const auto join_start = Clock::now();
  {
    std::unique_lock lock(s.m);
    const auto deadline = join_start + std::chrono::duration<double>(options_.join_timeout_s);
    auto all_ready = [&] {
      return std::all_of(s.seats.begin(), s.seats.end(), [](const auto& a) { return a.ready; });
    };
    while (!all_ready() && !stop_.load() && Clock::now() < deadline) {
      s.cv.wait_for(lock, std::chrono::milliseconds(50));
      lock.unlock();
      publish_status(msgs::RUN_GATHERING, -1);
      lock.lock();
    }
    if (stop_.load()) return kSimInterrupted;
    if (!all_ready()) {
      std::string missing;
      for (std::size_t i = 0; i < s.seats.size(); ++i) {
        if (!s.seats[i].ready) missing += " " + std::to_string(scenario.uavs[i].id);
      }
      spdlog::error("[swarm-sim] agents{} did not join within {} s", missing,
                    options_.join_timeout_s);
      return kSimFailure;
    }
  }
  const double join_s = seconds_since(join_start);
  spdlog::info("[swarm-sim] all {} agents joined in {:.2f} s", n, join_s);
  s.progress->all_joined(n, join_s);

  Plant plant(scenario);
  const std::int64_t steps = scenario.params.num_steps();
  const GuidanceConfig config = GuidanceConfig::from_scenario(scenario);
  std::vector<InputVector> held(scenario.uavs.size(), InputVector::Zero());
  std::vector<int> held_target(scenario.uavs.size(), kCentroid);
  std::vector<std::uint64_t> missed(scenario.uavs.size(), 0);
  TickRecord record;
  nlohmann::json losses = nlohmann::json::array();
  std::uint64_t digest_mismatch_ticks = 0, rounds_repeated = 0;
  const auto run_start = Clock::now();
  auto last_progress = run_start;
  std::vector<double> tick_latency_ms;
  tick_latency_ms.reserve(static_cast<std::size_t>(std::min<std::int64_t>(steps + 1, 1 << 22)));

  auto publish_tick = [&](std::int64_t k, std::int32_t round, const std::vector<int>& roster,
                          bool finished) {
    msgs::TickInfo t;
    t.run_id(s.run_id);
    t.tick(k);
    t.t(static_cast<double>(k) * scenario.params.dt);
    t.round(round);
    t.roster(roster);
    t.finished(finished);
    tick_writer->write(&t);
    s.keeper->note_write(tick_writer);
  };

  try {
    for (std::int64_t k = 0; k <= steps; ++k) {
      if (stop_.load()) {
        spdlog::warn("[swarm-sim] interrupted at tick {}: no outputs written", k);
        return kSimInterrupted;
      }
      if (options_.mode == RunMode::kRealtime) {
        // Realtime: tick k starts at wall time k dt after the start, whatever the agents do.
        std::this_thread::sleep_until(
            run_start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                            static_cast<double>(k) * scenario.params.dt)));
      } else if (options_.max_rate > 0.0) {
        // Paced lockstep (--max-rate): the same ticks, no sooner than k / rate after tick 0.
        std::this_thread::sleep_until(
            run_start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                            static_cast<double>(k) / options_.max_rate)));
      }
      const auto tick_start = Clock::now();
      // Apply losses and rejoins noticed since the last tick.
      std::vector<int> roster;
      {
        std::lock_guard lock(s.m);
        s.current_tick = k;
        s.current_round = 0;
        s.controls.clear();
        s.confirm_lease_losses();
        for (std::size_t i = 0; i < s.seats.size(); ++i) {
          PlantVehicle& v = plant.vehicles()[i];
          if (s.seats[i].lost_pending) {
            s.seats[i].lost_pending = false;
            if (v.status == VehicleStatus::kActive) {
              v.status = VehicleStatus::kLost;
              losses.push_back({{"uav", v.id}, {"tick", k}, {"t", plant.time()},
                                {"silent_s", seconds_since(s.seats[i].last_control)}});
            }
          }
          if (s.seats[i].rejoin_pending && s.seats[i].ready) {
            s.seats[i].rejoin_pending = false;
            if (v.status == VehicleStatus::kLost) {
              v.status = VehicleStatus::kActive;
              spdlog::info("[swarm-sim] agent {} rejoined at tick {}", v.id, k);
            }
          }
          if (v.status == VehicleStatus::kActive && s.seats[i].ready) roster.push_back(v.id);
        }
      }
      publish_status(msgs::RUN_RUNNING, k);
      std::int32_t round = 0;
      publish_tick(k, round, roster, false);
      for (std::size_t i = 0; i < plant.vehicles().size(); ++i) {
        const PlantVehicle& v = plant.vehicles()[i];
        msgs::UavState st;
        st.uav_id(v.id);
        st.run_id(s.run_id);
        st.tick(k);
        st.t(plant.time());
        st.rx(v.x[kRx]);
        st.ry(v.x[kRy]);
        st.theta(v.x[kTheta]);
        st.v(v.x[kV]);
        st.omega(v.x[kOmega]);
        st.rz(v.x[kRz]);
        st.vz(v.x[kVz]);
        st.status(to_wire(v.status));
        state_writers[i]->write(&st);
      }

      // Collect the controls of tick k.
      std::map<int, msgs::Control> got;
      {
        std::unique_lock lock(s.m);
        if (options_.mode == RunMode::kLockstep) {
          auto last_change = Clock::now();
          while (true) {
            if (stop_.load()) break;
            // An agent lost during the tick: shrink the roster and run the tick again.
            s.confirm_lease_losses();
            bool shrunk = false;
            for (std::size_t i = 0; i < s.seats.size(); ++i) {
              PlantVehicle& v = plant.vehicles()[i];
              if (s.seats[i].lost_pending && v.status == VehicleStatus::kActive) {
                s.seats[i].lost_pending = false;
                v.status = VehicleStatus::kLost;
                losses.push_back({{"uav", v.id}, {"tick", k}, {"t", plant.time()},
                                  {"silent_s", seconds_since(s.seats[i].last_control)}});
                roster.erase(std::remove(roster.begin(), roster.end(), v.id), roster.end());
                shrunk = true;
              }
            }
            if (shrunk) {
              ++round;
              ++rounds_repeated;
              s.current_round = round;
              s.controls.clear();
              lock.unlock();
              publish_status(msgs::RUN_RUNNING, k);
              publish_tick(k, round, roster, false);
              lock.lock();
              last_change = Clock::now();
              continue;
            }
            const bool complete = std::all_of(roster.begin(), roster.end(), [&](int id) {
              return s.controls.count(id) != 0;
            });
            if (complete) break;
            // Tick 0 also waits for the agents to match EACH OTHER (their rows of tick 0):
            // discovery that is still going on after every agent matched the sim — minutes
            // for 100 participants on 2 cores — so it gets the join timeout if that is longer.
            const double stall_limit_s = k == 0 ? std::max(options_.stall_timeout_s,
                                                           options_.join_timeout_s)
                                                : options_.stall_timeout_s;
            if (seconds_since(last_change) > stall_limit_s) {
              std::string waiting;
              for (int id : roster) {
                if (!s.controls.count(id)) waiting += " " + std::to_string(id);
              }
              throw std::runtime_error("tick " + std::to_string(k) + " stalled for " +
                                       std::to_string(stall_limit_s) +
                                       " s waiting for agents" + waiting);
            }
            s.cv.wait_for(lock, std::chrono::milliseconds(20));
          }
        } else {
          // Realtime: the tick closes on the wall clock, whatever has arrived.
          const auto deadline =
              run_start + std::chrono::duration<double>(static_cast<double>(k + 1) *
                                                         scenario.params.dt);
          while (!stop_.load() && Clock::now() < deadline) {
            const bool complete = std::all_of(roster.begin(), roster.end(), [&](int id) {
              return s.controls.count(id) != 0;
            });
            if (complete) break;
            s.cv.wait_until(lock, deadline);
          }
        }
        got = s.controls;
      }
      if (stop_.load()) continue;  // handled at the top of the loop

      // The decentralized assignment must equal what the sim computes centrally.
      std::vector<DistanceReport> table;
      const TargetField field = evaluate_targets(scenario, plant.time());
      for (const PlantVehicle& v : plant.vehicles()) {
        if (std::binary_search(roster.begin(), roster.end(), v.id)) {
          table.push_back(make_distance_report(v.id, footprint_output(v.x, config.sensor), field));
        }
      }
      const Assignment central = assign(config.assignment, table, config.num_targets);
      const std::uint64_t central_digest = assignment_digest(central);
      bool mismatch = false;

      record.k = k;
      record.t = plant.time();
      record.uavs.resize(plant.vehicles().size());
      std::vector<InputVector> controls(plant.vehicles().size(), InputVector::Zero());
      for (std::size_t i = 0; i < plant.vehicles().size(); ++i) {
        const PlantVehicle& v = plant.vehicles()[i];
        UavTickRecord& r = record.uavs[i];
        r.id = v.id;
        r.status = v.status;
        r.x = v.x;
        r.gamma = footprint_output(v.x, config.sensor);
        r.u.setZero();
        if (v.status != VehicleStatus::kActive) continue;
        if (const auto c = got.find(v.id); c != got.end()) {
          held[i] = InputVector(c->second.u1(), c->second.u2(), c->second.u3());
          held_target[i] = c->second.assigned_target();
          if (c->second.assignment_digest() != central_digest ||
              c->second.assigned_target() != central.target_of(v.id)) {
            mismatch = true;
          }
        } else {
          ++missed[i];  // realtime: late or missing, the previous control is held
        }
        r.u = held[i];
        r.target_index = held_target[i];
        r.ref = reference_for(field, held_target[i], v.altitude_cmd).R;
        controls[i] = held[i];
      }
      digest_mismatch_ticks += mismatch;
      recorder->record(record);
      tick_latency_ms.push_back(seconds_since(tick_start) * 1e3);
      if (k < steps) plant.step(controls);

      if ((!options_.quiet || s.progress->enabled()) &&
          (seconds_since(last_progress) >= 1.0 || k == steps)) {
        last_progress = Clock::now();
        const double wall = seconds_since(run_start);
        const double rate = wall > 0 ? static_cast<double>(k + 1) / wall : 0.0;
        s.progress->tick(k + 1, steps + 1, plant.time(), scenario.params.t_end, rate);
        if (!options_.quiet) {
          std::fprintf(stderr, "[swarm-sim] t = %.2f / %.2f s, tick %lld / %lld, %.0f ticks/s\n",
                       plant.time(), scenario.params.t_end, static_cast<long long>(k + 1),
                       static_cast<long long>(steps + 1), rate);
        }
      }
    }
  } catch (const std::exception& e) {
    spdlog::error("[swarm-sim] run failed: {}", e.what());
    publish_status(msgs::RUN_FINISHED, plant.tick());
    publish_tick(plant.tick(), 0, {}, true);
    return kSimFailure;
  }
  if (stop_.load()) return kSimInterrupted;
  publish_status(msgs::RUN_FINISHED, steps + 1);
  publish_tick(steps + 1, 0, {}, true);

  const double wall = seconds_since(run_start);
  std::vector<double> lat = tick_latency_ms;
  std::sort(lat.begin(), lat.end());
  auto pct = [&](double p) {
    return lat.empty() ? 0.0 : lat[static_cast<std::size_t>(p * static_cast<double>(lat.size() - 1))];
  };
  nlohmann::json missed_json = nlohmann::json::object();
  std::uint64_t missed_total = 0;
  for (std::size_t i = 0; i < missed.size(); ++i) {
    missed_total += missed[i];
    if (missed[i]) missed_json[std::to_string(scenario.uavs[i].id)] = missed[i];
  }
  nlohmann::json extra;
  {
    std::lock_guard lock(s.m);
    extra["mode"] = std::string(to_string(options_.mode));
    extra["distributed"] = {
        {"run_id", s.run_id},
        {"domain", options_.transport.domain_id},
        {"liveliness_lease_s", lease_s},
        {"heartbeat_period_s", sizing.heartbeat_period()},
        {"agents", n},
        {"join_s", join_s},
        {"wall_s", wall},
        {"ticks_per_s", static_cast<double>(steps + 1) / wall},
        {"tick_latency_ms", {{"p50", pct(0.5)}, {"p99", pct(0.99)}, {"max", lat.empty() ? 0.0 : lat.back()}}},
        {"losses", losses},
        {"rounds_repeated", rounds_repeated},
        {"assignment_mismatch_ticks", digest_mismatch_ticks},
        {"missed_controls", missed_total},
        {"missed_controls_by_uav", missed_json},
        {"missed_fraction", static_cast<double>(missed_total) /
                                std::max<double>(1.0, static_cast<double>((steps + 1) * n))},
        {"late_controls", s.late_controls},
        {"lease_flaps", s.lease_flaps},
        {"rejected_controls",
         {{"nonfinite", s.rejected_nonfinite},
          {"unknown_id", s.rejected_unknown_id},
          {"not_owner", s.rejected_not_owner},
          {"future", s.rejected_future},
          {"malformed", s.rejected_malformed}}}};
  }
  try {
    recorder->finish(extra);
  } catch (const std::exception& e) {
    spdlog::error("[swarm-sim] {}", e.what());
    return kSimFailure;
  }
  spdlog::info("[swarm-sim] done: {} ticks in {:.2f} s ({:.0f} ticks/s), outputs in {}",
               steps + 1, wall, static_cast<double>(steps + 1) / wall, out.string());
  s.progress->finished(steps + 1, wall, static_cast<double>(steps + 1) / wall);
  // Give the agents a moment to read the final TickInfo before the participant goes.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  return kSimOk;
}

}  // namespace swarm::middleware
