#pragma once
// The `swarm` command's subcommands. main.cpp parses arguments and calls these; each
// returns the process exit status (swarm::ExitCode: 0 ok, 1 run failure, 2 bad input, 130
// interrupted).

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "common/exit_code.hpp"
#include "middleware/transport_options.hpp"

namespace swarm::cli {

// The one exit-status table (common/exit_code.hpp), also spelled swarm::cli::kExit... here.
using swarm::kExitBadInput;
using swarm::kExitFailure;
using swarm::kExitInterrupted;
using swarm::kExitOk;

struct RunOptions {
  std::string scenario;             ///< path or builtin name; empty = default scenario
  std::string out_dir;              ///< empty = out/<scenario name>, for a safe name only (exit 2 otherwise)
  std::vector<std::string> sets;    ///< --set key=value
  std::int64_t every = 1;           ///< trajectory every K-th tick
  bool plot = false;
  bool replay = true;               ///< write OUT/replay.html after the run (--no-replay: false)
  bool quiet = false;
  bool in_process = false;          ///< true: run_in_process; false: the launcher (launcher.hpp)
  int threads = 0;                  ///< --in-process threads; 0 = the hardware's thread count
  // Distributed run only (rejected with --in-process):
  std::string mode = "lockstep";    ///< lockstep | realtime
  middleware::TransportOptions transport;  ///< --domain, --dds-*: forwarded to every process
  double join_timeout_s = 0.0;      ///< > 0: --join-timeout for every process
  double max_rate = 0.0;            ///< > 0: lockstep at most this many ticks/s (swarm-sim --max-rate)
  bool view = false;                ///< serve the live view (tools/swarm/watch.hpp) during the run
  int view_port = 0;                ///< its port on 127.0.0.1; 0 = a free one
};

/// [s] How long `swarm run --view` keeps serving after the run, so that open pages fetch
/// the final state.
inline constexpr double kViewLingerS = 2.0;

/// Validates the scenario (exit 2 on bad input, before anything runs or is spawned), runs it
/// in this process or as a swarm of processes, then plots if asked.
int run_command(const RunOptions& options, const std::atomic<bool>& stop);
int validate_command(const std::string& scenario, const std::vector<std::string>& sets);
int list_command();

/// Prints the end-of-run summary of a summary.json (docs/outputs.md) to stdout. Throws
/// nlohmann::json::exception if a key it shows is missing or has the wrong type.
void print_summary(const nlohmann::json& summary, const std::filesystem::path& out);

/// Draws the PNG plots of a finished run with tools/plot_run.py (python3-matplotlib), started
/// from an argument vector (fork/exec, no shell; any folder name). Exit 0, or 1 if the script
/// is missing, cannot start or fails (its messages go to stderr).
int plot_command(const std::string& out_dir);

/// Writes OUT/replay.html of a finished run (docs/viewer.md). `scenario` (file or builtin
/// name, with `sets`) is the scenario the run flew; empty = the builtin named in summary.json.
/// Exit 2 (a message naming the file and line) on a missing, truncated or mismatched run folder.
int view_command(const std::string& out_dir, const std::string& scenario,
                 const std::vector<std::string>& sets, bool quiet = false);

}  // namespace swarm::cli
