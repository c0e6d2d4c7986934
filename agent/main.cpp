// swarm-agent: one UAV of a dds-swarm run. Parses arguments, installs signal handlers and
// runs the stock SwarmAgent (agent/swarm_agent.hpp). It needs only its id and the domain:
// the scenario comes from the sim over DDS.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <csignal>

#include "agent/swarm_agent.hpp"
#include "middleware/run_id.hpp"
#include "middleware/transport_cli.hpp"

namespace {
swarm::middleware::SwarmAgent* g_agent = nullptr;
extern "C" void on_signal(int) {
  if (g_agent != nullptr) g_agent->stop();
}
}  // namespace

int main(int argc, char** argv) {
  swarm::middleware::AgentOptions options;
  CLI::App app{"swarm-agent: one UAV of a dds-swarm run (loopback-only DDS unless told otherwise)"};
  app.add_option("--id", options.uav_id, "UAV id of the scenario")->required();
  swarm::middleware::add_transport_options(app, options.transport);
  app.add_option("--join-timeout", options.join_timeout_s, "Seconds to wait for a sim's scenario (and at least this long for its first tick)")
      ->check(CLI::PositiveNumber);
  app.add_option("--sim-timeout", options.sim_timeout_s, "Seconds of sim silence before leaving")
      ->check(CLI::PositiveNumber);
  std::string run_id;
  app.add_option("--run-id", run_id,
                 "Join only the run with this id (hex, as the sim logs it; swarm run passes it). "
                 "Default: the first sim heard");
  try {
    app.parse(argc, argv);
    if (!run_id.empty()) {
      options.expected_run_id = swarm::middleware::parse_run_id(run_id);
      if (!options.expected_run_id) throw CLI::ValidationError("--run-id", "must be 1-16 hex digits, not 0");
    }
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : swarm::kExitBadInput;
  }
  spdlog::set_pattern("%H:%M:%S.%e %^%l%$ %v");
  options.transport.name_timeout_s = options.join_timeout_s;  // --dds-peer NAME: retried that long
  swarm::middleware::SwarmAgent agent(options, swarm::middleware::stock_policy());
  g_agent = &agent;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const int rc = agent.run();
  g_agent = nullptr;
  return rc;
}
