// custom_agent: a UAV agent with its own allocator and controller, written against the
// public SwarmAgent library (agent/swarm_agent.hpp). It joins a swarm like swarm-agent does
// and flies beside stock agents; only the Policy differs:
//   allocator:  every UAV inside D takes its nearest target (ties: lower index), however many
//               others take the same one; outside D it flies to the centroid.
//   controller: the paper's feedback-linearizing control without repulsion, each |u_i|
//               clamped to --u-limit.
// The digest it reports is that of the assignment it believes in; the sim counts mismatches.
//
//   custom_agent --id 3 --domain 7 [--u-limit 20] [transport options]
#include <CLI/CLI.hpp>
#include <algorithm>
#include <csignal>
#include <stdexcept>
#include <string>

#include "agent/swarm_agent.hpp"
#include "common/guidance.hpp"
#include "common/target_motion.hpp"
#include "middleware/transport_cli.hpp"

namespace mw = swarm::middleware;

namespace {

mw::SwarmAgent* g_agent = nullptr;
extern "C" void on_signal(int) {
  if (g_agent != nullptr) g_agent->stop();
}

// Nearest target of one row of the table, or the centroid when its footprint is outside D.
int nearest_target(const swarm::DistanceRow& row) {
  if (!row.inside_area || row.distances.empty()) return swarm::kCentroid;
  const auto it = std::min_element(row.distances.begin(), row.distances.end());  // first min
  return static_cast<int>(it - row.distances.begin());
}

mw::PolicyFactory nearest_saturated_policy(double u_limit) {
  return [u_limit](const swarm::Scenario& scenario, int uav_id) -> mw::Policy {
    const auto uav = std::find_if(scenario.uavs.begin(), scenario.uavs.end(),
                                  [uav_id](const swarm::UavSpec& u) { return u.id == uav_id; });
    if (uav == scenario.uavs.end())
      throw std::invalid_argument("UAV " + std::to_string(uav_id) + " is not in the scenario");
    const double altitude_cmd = uav->altitude_cmd;
    const auto config = swarm::GuidanceConfig::from_scenario(scenario);

    return [config, altitude_cmd, u_limit](const mw::TickContext& ctx) {
      swarm::Assignment assignment;  // what this agent believes every UAV does (id order)
      for (const swarm::DistanceRow& row : ctx.table)
        assignment.entries.push_back({row.uav_id, nearest_target(row)});
      const int target = assignment.target_of(ctx.uav_id);

      const swarm::TargetField field = swarm::evaluate_targets(*ctx.scenario, ctx.t);
      const swarm::Reference ref = swarm::reference_for(field, target, altitude_cmd);
      const swarm::ControlResult control =
          swarm::compute_control(ctx.state, ref, Eigen::Vector3d::Zero(), config.sensor,
                                 config.vehicle, config.gains, config.rz_min);

      mw::TickOutput out;
      out.u = control.u.cwiseMax(-u_limit).cwiseMin(u_limit);
      out.assigned_target = target;
      out.assignment_digest = mw::assignment_digest(assignment);
      out.assignment = assignment;  // for summary.json "links" under emulated links
      return out;
    };
  };
}

}  // namespace

int main(int argc, char** argv) {
  mw::AgentOptions options;
  double u_limit = 20.0;
  CLI::App app{"custom_agent: nearest-target allocator, saturated control, no repulsion"};
  app.add_option("--id", options.uav_id, "UAV id of the scenario")->required();
  app.add_option("--u-limit", u_limit, "Bound on each |u_i|")->check(CLI::PositiveNumber);
  mw::add_transport_options(app, options.transport);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : swarm::kExitBadInput;
  }
  mw::SwarmAgent agent(options, nearest_saturated_policy(u_limit));
  g_agent = &agent;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const int rc = agent.run();
  g_agent = nullptr;
  return rc;
}
