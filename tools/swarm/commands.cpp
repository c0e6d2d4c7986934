#include "tools/swarm/commands.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <string_view>
#include <thread>

#include "common/output_folder.hpp"
#include "common/scenario.hpp"
#include "sim/in_process_run.hpp"
#include "tools/process/process.hpp"
#include "tools/swarm/launcher.hpp"
#include "tools/swarm/log.hpp"
#include "tools/swarm/watch.hpp"
#include "viewer/live_server.hpp"
#include "viewer/replay.hpp"

namespace swarm::cli {
namespace {

std::vector<ParamOverride> parse_sets(const std::vector<std::string>& sets) {
  std::vector<ParamOverride> out;
  for (const std::string& s : sets) out.push_back(parse_override(s));
  return out;
}

/// Debian's python3-matplotlib lives with /usr/bin/python3 (a python3 earlier on PATH — pyenv,
/// venv — may lack it); else the first executable python3 on PATH; empty if none.
std::filesystem::path plot_python() {
  if (process::is_executable("/usr/bin/python3")) return "/usr/bin/python3";
  const char* path = std::getenv("PATH");
  std::string_view rest = path != nullptr ? path : "";
  while (!rest.empty()) {
    const std::size_t colon = rest.find(':');
    const std::string_view dir = rest.substr(0, colon);
    rest = colon == std::string_view::npos ? std::string_view() : rest.substr(colon + 1);
    if (dir.empty()) continue;  // an empty entry would mean the working directory: not trusted
    const std::filesystem::path candidate = std::filesystem::path(dir) / "python3";
    if (candidate.is_absolute() && process::is_executable(candidate)) return candidate;
  }
  return {};
}

std::filesystem::path plot_script() {
  for (const char* candidate : {SWARM_PLOT_SCRIPT_SOURCE, SWARM_PLOT_SCRIPT_INSTALLED}) {
    if (std::filesystem::exists(candidate)) return candidate;
  }
  return {};
}

// A number for people: 6 significant digits (a time 7.640000000000001 s prints as 7.64).
std::string human(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

void print_summary(const nlohmann::json& s, const std::filesystem::path& out) {
  std::cout << "scenario " << s.at("scenario").get<std::string>() << ": "
            << s.at("status").get<std::string>() << ", t = " << human(s.at("t_end").get<double>()) << " s, "
            << s.at("ticks").get<long long>() << " ticks\n";
  for (const auto& u : s.at("uavs")) {
    const int assigned = u.at("final_assignment").get<int>();
    const auto& converged = u.at("convergence_time");
    std::cout << "  uav " << u.at("id") << ": " << u.at("status").get<std::string>() << ", assigned "
              << (assigned < 0 ? std::string("centroid") : "target " + std::to_string(assigned))
              << ", final xy error " << human(u.at("final_error_xy").get<double>())
              << " m, converged at "
              << (converged.is_null() ? std::string("never") : human(converged.get<double>()) + " s")
              << "\n";
  }
  if (const auto& m = s.at("min_pair_distance"); !m.is_null()) {
    std::cout << "  min pair distance " << human(m.at("value").get<double>()) << " m at t = "
              << human(m.at("t").get<double>()) << " s (uavs " << m.at("pair").at(0) << ", " << m.at("pair").at(1) << ")\n";
  }
  std::cout << "  collision (< " << human(s.at("collision_radius").get<double>()) << " m): "
            << (s.at("collision").get<bool>() ? "YES " + s.at("collision_pairs").dump() : "no") << "\n";
  std::cout << "outputs in " << out.string() << "\n";
}

int validate_command(const std::string& scenario_arg, const std::vector<std::string>& sets) {
  try {
    const Scenario s = load_scenario(scenario_arg.empty() ? kDefaultScenario : scenario_arg,
                                     parse_sets(sets));
    std::cout << s.source << ": ok (" << s.name << ", " << s.uavs.size() << " UAVs, "
              << s.targets.size() << " targets, " << s.params.num_steps() << " steps of "
              << s.params.dt << " s)\n";
    return kExitOk;
  } catch (const ScenarioError& e) {
    log().error("{}", e.what());
    return kExitBadInput;
  }
}

int list_command() {
  for (const std::string& name : builtin_scenario_names()) std::cout << name << "\n";
  return kExitOk;
}

int plot_command(const std::string& out_dir) {
  const std::filesystem::path script = plot_script();
  if (script.empty()) {
    log().error("plot_run.py not found (looked in {} and {})", SWARM_PLOT_SCRIPT_SOURCE,
                SWARM_PLOT_SCRIPT_INSTALLED);
    return kExitFailure;
  }
  const std::filesystem::path python = plot_python();
  if (python.empty()) {
    log().error("plotting needs python3 (/usr/bin/python3 with python3-matplotlib): none found");
    return kExitFailure;
  }
  // An argument vector, no shell: any folder name is passed as it is ("--": also one that
  // starts with '-').
  process::SpawnOptions spawn;
  spawn.argv = {python.string(), script.string(), "--", out_dir};
  try {
    const process::DefaultSigchld sigchld;
    process::Child child = process::Child::spawn(spawn);
    const process::ExitStatus status = child.wait();
    if (!status.ok()) {
      log().error("plotting failed: {} {} -- {} {}", python.string(), script.string(), out_dir,
                  status.describe());
      return kExitFailure;
    }
  } catch (const process::SpawnError& e) {
    log().error("plotting failed: {}", e.what());
    return kExitFailure;
  }
  return kExitOk;
}

int view_command(const std::string& out_dir, const std::string& scenario_arg,
                 const std::vector<std::string>& sets, bool quiet) {
  try {
    const Scenario scenario = viewer::scenario_of_run(out_dir, scenario_arg, parse_sets(sets));
    const std::filesystem::path page = viewer::write_replay(out_dir, scenario);
    if (!quiet) std::cout << "replay: " << page.string() << " (" << std::filesystem::file_size(page) << " bytes)\n";
    return kExitOk;
  } catch (const viewer::ReplayError& e) {
    log().error("{}", e.what());
    return kExitBadInput;
  } catch (const ScenarioError& e) {
    log().error("{}", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    log().error("replay: {}", e.what());
    return kExitFailure;
  }
}

namespace {

int run_distributed(const RunOptions& options, const Scenario& scenario,
                    const std::filesystem::path& out, const std::atomic<bool>& stop) {
  LaunchOptions launch;
  launch.scenario = options.scenario.empty() ? std::string(kDefaultScenario) : options.scenario;
  launch.sets = options.sets;
  launch.out_dir = out.string();
  launch.every = options.every;
  launch.mode = options.mode;
  launch.domain = static_cast<int>(options.transport.domain_id);
  launch.transport_args = options.transport.to_args();
  launch.quiet = options.quiet;
  launch.join_timeout_s = options.join_timeout_s;
  launch.max_rate = options.max_rate;
  std::vector<int> ids;
  for (const UavSpec& u : scenario.uavs) ids.push_back(u.id);
  return launch_swarm(launch, stop, std::move(ids));
}

int run_here(const RunOptions& options, const Scenario& scenario, const std::filesystem::path& out,
             const std::atomic<bool>& stop) {
  try {
    RunRecorder recorder(scenario, out, options.every);
    const auto start = std::chrono::steady_clock::now();
    auto last_print = start;
    auto progress = [&](const RunProgress& p) {
      if (options.quiet) return;
      const auto now = std::chrono::steady_clock::now();
      if (now - last_print < std::chrono::seconds(1) && p.k != p.total) return;
      last_print = now;
      const double wall = std::chrono::duration<double>(now - start).count();
      log().info("[swarm] t = {:.2f} / {:.2f} s, tick {} / {}, {:.0f} ticks/s", p.t, scenario.params.t_end,
                 p.k, p.total, wall > 0 ? static_cast<double>(p.k) / wall : 0.0);
    };
    const int threads = options.threads > 0 ? options.threads : WorkerPool::hardware_threads();
    run_in_process(scenario, recorder, &stop, progress, {}, threads);
    const nlohmann::json summary = recorder.finish({{"mode", "in-process"}});
    if (!options.quiet) print_summary(summary, out);
  } catch (const std::exception& e) {
    if (stop.load()) {
      log().info("interrupted: no outputs written");
      return kExitInterrupted;
    }
    log().error("{}", e.what());
    return kExitFailure;
  }
  return kExitOk;
}

// `swarm run --view`: the watcher listens before anything is started (a port in use is bad
// input, nothing runs); the URL is printed even with --quiet (the port must be known).
int start_view(const RunOptions& options, std::unique_ptr<Watcher>& watcher) {
  if (options.in_process) {
    log().error("--view watches the swarm of processes (its telemetry topic): drop --in-process");
    return kExitBadInput;
  }
  WatchOptions w;
  w.transport = options.transport;
  w.port = options.view_port;
  w.quiet = options.quiet;
  try {
    watcher = std::make_unique<Watcher>(w);
  } catch (const viewer::PortError& e) {
    log().error("{} (--port 0 picks a free port)", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    log().error("cannot start the live view: {}", e.what());
    return kExitFailure;
  }
  log().info("live view: {}", watcher->url());
  return kExitOk;
}

// Open pages poll at least every second: kViewLingerS lets them fetch the final state.
void linger_view(const std::atomic<bool>& stop) {
  const auto until = std::chrono::steady_clock::now() +
                     std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(kViewLingerS));
  while (!stop.load() && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

}  // namespace

int run_command(const RunOptions& options, const std::atomic<bool>& stop) {
  if (options.in_process && options.mode != "lockstep") {
    log().error("--mode {} needs the swarm of processes (drop --in-process)", options.mode);
    return kExitBadInput;
  }
  if (options.max_rate > 0 && options.mode != "lockstep") {
    log().error("--max-rate is a lockstep option (realtime runs at 1 / dt)");
    return kExitBadInput;
  }
  try {
    middleware::validate(options.transport);
  } catch (const middleware::TransportError& e) {
    log().error("{}", e.what());
    return kExitBadInput;
  }
  Scenario scenario;
  std::filesystem::path out;
  try {
    scenario = load_scenario(options.scenario.empty() ? kDefaultScenario : options.scenario,
                             parse_sets(options.sets));
    // out/<name> only for a safe name (common/output_folder.hpp); else --out is needed.
    out = options.out_dir.empty() ? default_output_folder(scenario) : std::filesystem::path(options.out_dir);
    if (!options.in_process) require_wire_limits(scenario);
  } catch (const ScenarioError& e) {
    log().error("{}", e.what());
    return kExitBadInput;
  }
  std::unique_ptr<Watcher> watcher;
  if (options.view) {
    if (const int view_rc = start_view(options, watcher); view_rc != kExitOk) return view_rc;
  }
  const int rc = options.in_process ? run_here(options, scenario, out, stop)
                                    : run_distributed(options, scenario, out, stop);
  if (rc != kExitOk) return rc;
  if (options.replay) {
    if (const int view_rc = view_command(out.string(), options.scenario.empty() ? kDefaultScenario : options.scenario,
                                         options.sets, options.quiet);
        view_rc != kExitOk) {
      return kExitFailure;  // the run's outputs are complete; only the page failed
    }
  }
  if (watcher) linger_view(stop);
  if (options.plot) return plot_command(out.string());
  return kExitOk;
}

}  // namespace swarm::cli
