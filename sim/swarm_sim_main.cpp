// swarm-sim: the shared plant of a distributed dds-swarm run. Parses arguments, installs
// signal handlers and runs SwarmSimApp (sim/swarm_sim_app.hpp).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <csignal>

#include "middleware/run_id.hpp"
#include "middleware/transport_cli.hpp"
#include "sim/progress.hpp"
#include "sim/swarm_sim_app.hpp"

namespace {
swarm::middleware::SwarmSimApp* g_app = nullptr;
extern "C" void on_signal(int) {
  if (g_app != nullptr) g_app->stop();
}
}  // namespace

int main(int argc, char** argv) {
  swarm::middleware::SimOptions options;
  std::vector<std::string> sets;
  std::string mode = "lockstep";
  CLI::App app{"swarm-sim: the simulated plant of a distributed dds-swarm run"};
  app.add_option("scenario", options.scenario, "Scenario file or builtin name (default paper_fig5)");
  app.add_option("--set", sets, "Override a parameter: --set kappa=3")->take_all();
  app.add_option("--out", options.out_dir, "Output folder (default out/<scenario name>)");
  app.add_option("--every", options.every, "Write every K-th tick to trajectory.csv")
      ->check(CLI::PositiveNumber);
  app.add_option("--mode", mode, "lockstep | realtime")->check(CLI::IsMember({"lockstep", "realtime"}));
  swarm::middleware::add_transport_options(app, options.transport);
  app.add_option("--join-timeout", options.join_timeout_s, "Seconds for every agent to join")
      ->check(CLI::PositiveNumber);
  app.add_option("--stall-timeout", options.stall_timeout_s,
                 "Seconds a lockstep tick may wait for live agents before the run fails")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-rate", options.max_rate,
                 "Lockstep: at most this many ticks per second (100 at dt = 0.01 = real time; "
                 "default: as fast as the agents go)")
      ->check(CLI::PositiveNumber);
  app.add_flag("--quiet,-q", options.quiet, "No progress output");
  app.add_option("--progress-fd", options.progress_fd,
                 "Write JSON-lines progress to this open file descriptor (sim/progress.hpp)")
      ->check(CLI::Range(3, 1 << 20));
  std::string run_id;
  app.add_option("--run-id", run_id, "Run id (hex; default random): swarm run chooses it and tells the agents");
  try {
    app.parse(argc, argv);
    if (!run_id.empty()) {
      const auto id = swarm::middleware::parse_run_id(run_id);
      if (!id) throw CLI::ValidationError("--run-id", "must be 1-16 hex digits, not 0");
      options.run_id = *id;
    }
    for (const std::string& s : sets) options.sets.push_back(swarm::parse_override(s));
    if (options.max_rate > 0.0 && mode == "realtime") {
      throw CLI::ValidationError("--max-rate", "is a lockstep option (realtime runs at 1 / dt)");
    }
    if (options.progress_fd >= 0 && !swarm::progress_fd_usable(options.progress_fd)) {
      throw CLI::ValidationError("--progress-fd", std::to_string(options.progress_fd) + " is not open");
    }
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : swarm::kExitBadInput;
  } catch (const swarm::ScenarioError& e) {
    spdlog::error("{}", e.what());
    return swarm::kExitBadInput;
  }
  options.mode = swarm::middleware::parse_run_mode(mode);
  spdlog::set_pattern("%H:%M:%S.%e %^%l%$ %v");
  options.transport.name_timeout_s = options.join_timeout_s;  // --dds-peer NAME: retried that long
  swarm::middleware::SwarmSimApp sim(options);
  g_app = &sim;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const int rc = sim.run();
  g_app = nullptr;
  return rc;
}
