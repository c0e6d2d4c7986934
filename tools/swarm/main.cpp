// `swarm`: run, validate and plot dds-swarm scenarios. Parses arguments, installs signal
// handlers, and hands over to the subcommands in commands.cpp (`swarm run` without
// --in-process spawns and supervises the swarm of processes: launcher.cpp).

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <iostream>

#include "common/exit_code.hpp"
#include "common/scenario_params.hpp"
#include "middleware/topic_table.hpp"
#include "middleware/transport_cli.hpp"
#include "tools/swarm/commands.hpp"
#include "tools/swarm/compose.hpp"
#include "tools/swarm/watch.hpp"

namespace {
std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dds-swarm: cooperative 3-D path planning of UAV swarms over Fast DDS"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "dds-swarm 0.1.0");

  swarm::cli::RunOptions run;
  auto* run_cmd = app.add_subcommand("run", "Run a scenario (default: the builtin paper_fig5)");
  run_cmd->add_option("scenario", run.scenario, "Scenario file or builtin name (see `swarm list`)");
  run_cmd->add_option("--out", run.out_dir, "Output folder (default out/<scenario name>)");
  run_cmd->add_option("--set", run.sets, "Override a parameter: --set kappa=3 --set D.l=100")
      ->take_all();
  run_cmd->add_option("--every", run.every, "Write every K-th tick to trajectory.csv (plus the last)")
      ->check(CLI::PositiveNumber);
  run_cmd->add_flag("--plot", run.plot, "Draw PNG plots of the run (python3-matplotlib)");
  bool no_replay = false;
  run_cmd->add_flag("--no-replay", no_replay, "Do not write OUT/replay.html (docs/viewer.md)");
  run_cmd->add_flag("--quiet,-q", run.quiet, "No progress or summary output");
  auto* in_process = run_cmd->add_flag(
      "--in-process", run.in_process, "Compute the whole swarm in this process (default: one swarm-sim + one swarm-agent per UAV)");
  run_cmd->add_option("--threads", run.threads,
                      "--in-process: split each tick across N threads (default: the hardware's "
                      "thread count; every N gives byte-identical outputs)")
      ->check(CLI::PositiveNumber)
      ->needs(in_process);
  run_cmd->add_option("--mode", run.mode, "Distributed timing: lockstep (default) or realtime")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  // The transport options of swarm-sim / swarm-agent, forwarded to every process.
  std::vector<CLI::Option*> distributed_only =
      swarm::middleware::add_transport_options(*run_cmd, run.transport);
  auto* join = run_cmd->add_option("--join-timeout", run.join_timeout_s,
                                   "Seconds the processes wait for each other to join")
                   ->check(CLI::PositiveNumber);
  auto* max_rate = run_cmd->add_option("--max-rate", run.max_rate,
                                       "Lockstep: at most this many ticks per second (100 at "
                                       "dt = 0.01 = real time; default: as fast as it goes)")
                       ->check(CLI::PositiveNumber);
  auto* view = run_cmd->add_flag("--view", run.view,
                                 "Serve the live view of the run on http://127.0.0.1:PORT/ (docs/viewer.md)");
  run_cmd->add_option("--port", run.view_port, "Port of --view on 127.0.0.1 (default 0: a free one)")
      ->check(CLI::Range(0, 65535))
      ->needs(view);
  distributed_only.insert(distributed_only.end(), {join, max_rate});
  for (CLI::Option* option : distributed_only) in_process->excludes(option);

  std::string validate_scenario;
  std::vector<std::string> validate_sets;
  auto* validate_cmd = app.add_subcommand("validate", "Check a scenario file and report errors");
  validate_cmd->add_option("scenario", validate_scenario, "Scenario file or builtin name")->required();
  validate_cmd->add_option("--set", validate_sets, "Override a parameter")->take_all();

  auto* list_cmd = app.add_subcommand("list", "List the builtin scenarios");
  auto* params_cmd = app.add_subcommand("params", "Print the scenario parameter reference (markdown)");

  auto* topics_cmd = app.add_subcommand(
      "topics", "Print the DDS topic table (names, types, directions, QoS per mode) as markdown");

  swarm::cli::ComposeOptions compose;
  std::string compose_output;
  auto* compose_cmd = app.add_subcommand(
      "compose", "Print a Docker Compose file: a sim and one agent container per UAV (README \"Compose swarm\")");
  compose_cmd->add_option("scenario", compose.scenario, "Scenario file or builtin name (default paper_fig5)");
  compose_cmd->add_option("--set", compose.sets, "Override a parameter (forwarded to the sim)")->take_all();
  compose_cmd->add_option("--out", compose.out_dir,
                          "Host folder bind-mounted as the sim's output folder (default out/<scenario name>)");
  compose_cmd->add_option("--every", compose.every, "Write every K-th tick to trajectory.csv")
      ->check(CLI::PositiveNumber);
  compose_cmd->add_option("--mode", compose.mode, "lockstep (default) or realtime")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  swarm::middleware::TransportOptions compose_transport;  // the domain; compose sets the rest
  swarm::middleware::add_domain_option(*compose_cmd, compose_transport);
  compose_cmd->add_option("--image", compose.image, "Image of every service (default dds-swarm:latest)");
  compose_cmd->add_option("--subnet", compose.subnet,
                          "IPv4 subnet of the internal compose network (default 10.210.0.0/24)");
  compose_cmd->add_option("--join-timeout", compose.join_timeout_s,
                          "Seconds the processes wait for each other to join")
      ->check(CLI::PositiveNumber);
  compose_cmd->add_option("--max-rate", compose.max_rate,
                          "Lockstep: the sim runs at most this many ticks per second")
      ->check(CLI::PositiveNumber);
  compose_cmd->add_option("--user", compose.user,
                          "UID[:GID] the sim runs as (default: yours unless root, else the image's user)");
  compose_cmd->add_option("--external-network", compose.external_network,
                          "Attach to this EXISTING Docker network instead of an internal one (explicit "
                          "real-network use only; addresses still from --subnet)");
  auto* stack_flag = compose_cmd->add_flag(
      "--stack", compose.stack,
      "A Docker Swarm mode file for `docker stack deploy`: an attachable internal overlay network, "
      "peers by service name, agents restarted on failure (docs/docker.md)");
  compose_cmd->add_flag("--no-encrypt{false}", compose.encrypt,
                        "--stack: do not encrypt the overlay network (IPsec needs ESP in every node's kernel)")
      ->needs(stack_flag);
  compose_cmd->add_option("--placement", compose.placements,
                          "--stack: SERVICE=CONSTRAINT (SERVICE sim, agents or uav-<id>), e.g. "
                          "uav-3=node.hostname==host-b; repeatable")
      ->needs(stack_flag);
  compose_cmd->add_option("--run-id", compose.run_id,
                          "Run id (hex) for the sim and every agent (default: a fresh random one); "
                          "the agents join only that run's sim (docs/trust.md)");
  compose_cmd->add_option("--output,-o", compose_output, "Write the file here instead of stdout");

  swarm::cli::WatchOptions watch;
  auto* watch_cmd = app.add_subcommand(
      "watch", "Serve the live view of a swarm running on a DDS domain on http://127.0.0.1:PORT/ (docs/viewer.md)");
  swarm::middleware::add_transport_options(*watch_cmd, watch.transport);
  watch_cmd->add_option("--port", watch.port, "Port on 127.0.0.1 (default 0: a free one)")
      ->check(CLI::Range(0, 65535));
  watch_cmd->add_option("--wait", watch.wait_s, "Seconds to wait for a swarm to show up (default 10)")
      ->check(CLI::PositiveNumber);
  watch_cmd->add_option("--linger", watch.linger_s,
                        "Exit this many seconds after the run ends (default: serve until Ctrl-C)")
      ->check(CLI::NonNegativeNumber);
  watch_cmd->add_flag("--quiet,-q", watch.quiet, "Only the URL and errors");

  std::string plot_dir;
  auto* plot_cmd = app.add_subcommand("plot", "Draw the PNG plots of a finished run");
  plot_cmd->add_option("out_dir", plot_dir, "Output folder of a run")->required()->check(CLI::ExistingDirectory);

  std::string view_dir, view_scenario;
  std::vector<std::string> view_sets;
  auto* view_cmd = app.add_subcommand("view", "Write OUT_DIR/replay.html, the offline replay page of a finished run");
  view_cmd->add_option("out_dir", view_dir, "Output folder of a run")->required();
  view_cmd->add_option("--scenario", view_scenario,
                       "The scenario file the run flew (default: the builtin named in summary.json)");
  view_cmd->add_option("--set", view_sets, "The run's --set overrides")->take_all();

  // An unknown first word: CLI11 would only say "A subcommand is required", not naming it.
  if (argc > 1 && argv[1][0] != '-') {
    const std::string word = argv[1];
    std::string names;
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
      known = known || sub->check_name(word);
      names += (names.empty() ? "" : ", ") + sub->get_name();
    }
    if (!known) {
      std::cerr << "swarm: unknown subcommand '" << word << "' (one of: " << names
                << ")\nRun with --help for more information.\n";
      return swarm::kExitBadInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : swarm::kExitBadInput;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  run.replay = !no_replay;
  if (*run_cmd) return swarm::cli::run_command(run, g_stop);
  if (*view_cmd) return swarm::cli::view_command(view_dir, view_scenario, view_sets);
  if (*validate_cmd) return swarm::cli::validate_command(validate_scenario, validate_sets);
  if (*list_cmd) return swarm::cli::list_command();
  if (*params_cmd) {
    std::cout << swarm::param_reference_markdown();
    return std::cout ? swarm::kExitOk : swarm::kExitFailure;
  }
  if (*topics_cmd) {
    std::cout << swarm::middleware::topic_table_markdown();
    return std::cout ? swarm::kExitOk : swarm::kExitFailure;
  }
  if (*plot_cmd) return swarm::cli::plot_command(plot_dir);
  if (*watch_cmd) return swarm::cli::watch_command(watch, g_stop);
  if (*compose_cmd) {
    compose.domain = static_cast<int>(compose_transport.domain_id);
    return swarm::cli::compose_command(compose, compose_output);
  }
  return swarm::kExitBadInput;
}
