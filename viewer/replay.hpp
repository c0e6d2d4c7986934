#pragma once
// The replay page of a finished run: reads OUT/trajectory.csv and OUT/summary.json (formats
// in docs/outputs.md) and writes OUT/replay.html, one self-contained offline page (HTML, CSS
// and JavaScript of viewer/page/ embedded at build time, the run's data as JSON inside it).
// The page and the decimation rule are described in docs/viewer.md.
//
// Decimation (ReplayOptions): the page holds F frames, F = min(max_frames, max(2,
// max_cells / N)) for N UAVs. The ticks 0 .. num_steps are cut into windows of
// s = ceil((num_steps + 1) / F) ticks; a window's first recorded tick is a frame, and so is
// the run's last recorded tick. A frame's minimum separation is the minimum over every
// recorded tick of its window (so no close approach between frames is lost). Positions are
// rounded to cm. Trails are drawn for every UAV up to max_trail_uavs, else for every
// ceil(N / max_trail_uavs)-th UAV.

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "common/scenario.hpp"

namespace swarm::viewer {

struct ReplayOptions {
  std::int64_t max_frames = 2000;      ///< frames of the page at most (>= 2)
  std::int64_t max_cells = 1'500'000;  ///< frames x UAVs at most (the page's size)
  std::int64_t max_trail_uavs = 500;   ///< UAVs with a trail at most
};

/// Bad or missing run data. what() is "FILE:LINE: message" (LINE 0 when not about a line).
class ReplayError : public std::runtime_error {
 public:
  ReplayError(const std::filesystem::path& file, std::int64_t line, const std::string& message);
};

/// Frames F and window s (in ticks) of the decimation rule above for `uavs` UAVs and ticks
/// 0 .. num_steps.
struct FramePlan {
  std::int64_t frames = 0;
  std::int64_t window = 1;
};
FramePlan plan_frames(std::int64_t num_steps, std::int64_t uavs, const ReplayOptions& options);

/// The page's data (docs/viewer.md "Data") from `out_dir`'s trajectory.csv and summary.json,
/// with the targets and parameters of `scenario` (the scenario the run flew). Streams the
/// CSV (memory ~ the decimated frames). Throws ReplayError on a missing or unreadable file,
/// a malformed or truncated row, a UAV id not in `scenario`, ticks out of order, a summary
/// that does not match `scenario` (dt, t_end, ticks) or a trajectory that stops before the
/// last tick.
nlohmann::json build_replay_data(const std::filesystem::path& out_dir, const Scenario& scenario,
                                 const ReplayOptions& options = {});

/// The page: the embedded template with `data` inserted (every '<' of the JSON escaped, so
/// no text of the data can end the script element).
std::string render_replay_html(const nlohmann::json& data);

/// Builds the data and writes out_dir/replay.html atomically (a temporary file renamed into
/// place; an earlier replay.html stays until the new one is complete). Returns its path.
/// Throws ReplayError (bad input) or std::runtime_error (write failure).
std::filesystem::path write_replay(const std::filesystem::path& out_dir, const Scenario& scenario,
                                   const ReplayOptions& options = {});

/// The scenario of a finished run for `swarm view`: `scenario_arg` (a file or builtin name,
/// with `overrides`) if not empty, else the builtin named by summary.json's "scenario".
/// Throws ReplayError if summary.json is missing or malformed, or ScenarioError.
Scenario scenario_of_run(const std::filesystem::path& out_dir, const std::string& scenario_arg,
                         const std::vector<ParamOverride>& overrides);

}  // namespace swarm::viewer
