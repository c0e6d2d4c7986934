#pragma once
// The `swarm` command's subcommands. main.cpp parses arguments and calls these; each
// returns the process exit status (0 ok, 1 run failure, 2 bad input, 130 interrupted).

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

namespace swarm::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitInterrupted = 130;

struct RunOptions {
  std::string scenario;             ///< path or builtin name; empty = default scenario
  std::string out_dir;              ///< empty = out/<scenario name>
  std::vector<std::string> sets;    ///< --set key=value
  std::int64_t every = 1;           ///< trajectory every K-th tick
  bool plot = false;
  bool quiet = false;
  bool in_process = true;
};

int run_command(const RunOptions& options, const std::atomic<bool>& stop);
int validate_command(const std::string& scenario, const std::vector<std::string>& sets);
int list_command();

/// Draws the PNG plots of a finished run with tools/plot_run.py (python3-matplotlib).
int plot_command(const std::string& out_dir);

}  // namespace swarm::cli
