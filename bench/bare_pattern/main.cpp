// bare_pattern: dds-swarm's lockstep message pattern over bare Fast DDS, no computation
// (bare_pattern.hpp). The baseline of BENCHMARKS.md "Distributed"; tools/bench_distributed.py
// runs it beside `swarm run`.
//
//   bare_pattern run   --scenario bench/scenarios/lattice_10.yaml --status-mesh --domain 150
//   bare_pattern run   --n 10 --ticks 301 --domain 150 [--pose-peers grid:5]
//   bare_pattern sim   --n 10 --ticks 301 --domain 150 --json out.json   (processes by hand)
//   bare_pattern agent --id 3 --n 10 --domain 150
//
// `run` starts the sim and the N agents as child processes of itself (loopback DDS only),
// bounds every wait, reaps every child, and prints the sim's JSON result on stdout.
// Exit status (swarm::ExitCode): 0 ok, 1 run failure, 2 bad arguments, 130 interrupted.
#include <signal.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "middleware/topics.hpp"
#include "bench/bare_pattern/bare_pattern.hpp"
#include "common/exit_code.hpp"
#include "common/scenario.hpp"

namespace {

namespace bare = swarm::bench::bare;
namespace mw = swarm::middleware;

extern "C" void on_signal(int) { bare::g_stop.store(true); }

void add_common(CLI::App* cmd, bare::Options& o) {
  cmd->add_option("--n", o.n, "Number of agents (UAV ids 1..N)")->check(CLI::Range(1, 120));
  cmd->add_option("--ticks", o.ticks, "Ticks to run (swarm-sim runs t_end/dt + 1)")
      ->check(CLI::Range(1LL, 100000000LL));
  cmd->add_option("--targets", o.targets, "Distances per TargetDistances row")->check(CLI::Range(1, 1000));
  cmd->add_option("--pose-peers", o.fanout_text,
                  "Whose poses each agent waits for (every Pose goes to every agent): all | "
                  "grid:COLUMNS (the 8 lattice neighbours)");
  cmd->add_flag("--status-mesh", o.status_mesh,
                "Every agent also reads AgentStatus, as swarm-agent does (not part of a tick; "
                "its writers' liveliness is asserted every 0.05 s)");
  cmd->add_option("--domain", o.transport.domain_id, "DDS domain id (0..231)")->check(CLI::Range(0u, 231u));
  cmd->add_flag("--dds-shm", o.transport.shared_memory, "Add the shared-memory transport");
  cmd->add_option("--heartbeat-period", o.heartbeat_period_s,
                  "Reliable writers' heartbeat period [s] (default 0: as swarm, heartbeat_period_for(N))")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option_function<std::string>(
         "--dds-discovery", [&o](const std::string& v) { o.transport.discovery = mw::parse_discovery(v); },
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
}

void check_id(const bare::Options& o) {
  if (o.id < 1 || o.id > o.n) {
    throw std::invalid_argument("--id " + std::to_string(o.id) + " is not in 1..--n (" + std::to_string(o.n) +
                                ")");
  }
}

/// The pose schedule (--scenario or --pose-schedule) and what follows from it. Throws
/// std::invalid_argument, swarm::ScenarioError.
void load_schedule(bare::Options& o, bool agent) {
  if (!o.scenario.empty()) {
    o.schedule = swarm::bench::pose_schedule_of(swarm::load_scenario(o.scenario));
    o.n = o.schedule->num_uavs;
    o.ticks = o.schedule->num_ticks;
    o.targets = std::max(1, o.schedule->num_targets);
  } else if (!o.schedule_file.empty()) {
    std::ifstream in(o.schedule_file);
    if (!in) throw std::invalid_argument("--pose-schedule: cannot open " + o.schedule_file);
    o.schedule = swarm::bench::read_pose_schedule(in, o.schedule_file);
    if (o.schedule->num_uavs != o.n || o.schedule->num_ticks != o.ticks) {
      throw std::invalid_argument("--pose-schedule " + o.schedule_file + " is for " +
                                  std::to_string(o.schedule->num_uavs) + " agents and " +
                                  std::to_string(o.schedule->num_ticks) + " ticks, not --n " +
                                  std::to_string(o.n) + " --ticks " + std::to_string(o.ticks));
    }
  } else {
    return;
  }
  if (o.n > 120) throw std::invalid_argument("the scenario has more than 120 UAVs");
  if (agent) check_id(o);
}

}  // namespace

int main(int argc, char** argv) {
  bare::Options o;
  CLI::App app{
      "bare_pattern: dds-swarm's lockstep message pattern over bare Fast DDS (no maths), loopback only"};
  app.require_subcommand(1);
  auto* run = app.add_subcommand("run", "Start the sim and N agents, print the sim's JSON result");
  add_common(run, o);
  run->add_option("--json", o.json_file, "Also keep the result in this file");
  run->add_option("--logs", o.log_dir, "Folder for sim.log and agent_<id>.log (default: none)");
  run->add_option("--timeout", o.run_timeout_s, "Seconds the whole run may take")->check(CLI::PositiveNumber);
  auto* scenario_opt = run->add_option(
      "--scenario", o.scenario,
      "Replay this scenario's lockstep pose traffic (its pose peers and Pose addressing, tick by "
      "tick, computed before the run): N, ticks and targets come from it");
  for (const char* other : {"--n", "--ticks", "--targets", "--pose-peers"}) {
    scenario_opt->excludes(run->get_option(other));
  }
  auto* sim = app.add_subcommand("sim", "The sim process (prints or writes the JSON result)");
  add_common(sim, o);
  sim->add_option("--json", o.json_file, "Write the result here (default: stdout)");
  sim->add_option("--pose-schedule", o.schedule_file, "Pose schedule written by run --scenario");
  auto* agent = app.add_subcommand("agent", "One agent process");
  add_common(agent, o);
  agent->add_option("--id", o.id, "Agent / UAV id, 1..N")->required();
  agent->add_option("--pose-schedule", o.schedule_file, "Pose schedule written by run --scenario");
  try {
    app.parse(argc, argv);
    o.fanout = bare::parse_fanout(o.fanout_text);
    if (*agent) check_id(o);
    load_schedule(o, agent->parsed());
    if (o.heartbeat_period_s == 0.0) o.heartbeat_period_s = mw::heartbeat_period_for(o.n);
    if (o.fanout.grid_columns > o.n) {
      throw std::invalid_argument("--pose-peers " + o.fanout_text + ": more columns than agents");
    }
    mw::make_participant_qos("check", o.transport);  // domain / peer range problems, now
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? swarm::kExitOk : swarm::kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bare_pattern: error: %s\n", e.what());
    return swarm::kExitBadInput;
  }
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
  if (*run) return bare::run_all(o);
  if (*sim) return bare::run_sim(o);
  return bare::run_agent(o);
}
