#pragma once
// Pieces of the page's data (docs/viewer.md "Data") shared by the replay of a finished run
// (viewer/replay.hpp) and the live view of a running one (viewer/live_run.hpp).

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/scenario.hpp"

namespace swarm::viewer {

/// Values per UAV per frame in "positions": x, y, z, gamma_x, gamma_y [cm].
inline constexpr int kValuesPerUav = 5;

/// What comes from the scenario alone: "scenario" (name, description, source), "params"
/// ([key, value, unit] rows), "dt", "t_end", "area", "collision_radius", "uavs" (ids, in
/// the scenario's order) and "targets" (id, z, motion).
nlohmann::json scenario_page_data(const Scenario& scenario);

/// Little-endian Int32 array as base64 (the page reads it into an Int32Array).
std::string base64_int32(const std::vector<std::int32_t>& values);

/// Minimum 3-D distance between the bodies i with active[i] != 0 (+inf if fewer than two).
/// `order` is scratch space.
double min_separation(const std::vector<double>& x, const std::vector<double>& y,
                      const std::vector<double>& z, const std::vector<char>& active,
                      std::vector<std::size_t>& order);

/// Appends the targets' and then the centroid's x, y [cm] at time t [s] to `out`.
void append_target_positions(const Scenario& scenario, double t, std::vector<std::int32_t>& out);

/// Target id of a target INDEX of `scenario` (-1 = the centroid stays -1).
int target_id_of_index(const Scenario& scenario, int index);

/// "assign" of the page: [uav index, frame, target id] triples for every UAV at frame 0 and
/// for each change after, from `assigned` (frames x n target ids, frame-major).
nlohmann::json assignment_changes(const std::vector<int>& assigned, std::size_t n);

/// Minimum separations [m] rounded to cm, +inf as null.
nlohmann::json min_sep_json(const std::vector<double>& min_sep);

/// The page draws a trail for every trail_stride(n, max)-th of n UAVs (1 up to max).
std::int64_t trail_stride(std::int64_t n, std::int64_t max_trail_uavs);

/// Which page render_page() makes.
enum class PageKind {
  kReplay,  ///< offline: the Content-Security-Policy forbids every load
  kLive,    ///< served by the live server: the page may also fetch from its own origin
};

/// The page: the embedded template with `data` inserted (every '<' of the JSON escaped, so
/// no text of the data can end the script element).
std::string render_page(const nlohmann::json& data, PageKind kind);

}  // namespace swarm::viewer
