#pragma once
// The default output folder of a run, out/<scenario name>, and the rule a scenario name must
// satisfy to be used in it (docs/cli.md "Output folders and scenario names").
//
// A scenario file chooses its own `name:`, so the name is untrusted input: used unchecked, a
// name like "../../x" or "/abs/dir" would choose where outputs are written and which old
// trajectory.csv / summary.json are deleted first. A safe name has 1..64 characters from
// [A-Za-z0-9._-], does not start with '.' or '-', and contains no "..". A run whose scenario
// name is not safe needs an explicit --out (which is used as given).

#include <cstddef>
#include <filesystem>
#include <string_view>

#include "common/scenario.hpp"

namespace swarm {

inline constexpr std::size_t kMaxOutputNameLength = 64;

/// True if `name` may be used as a folder name under out/ (the rule above). Pure.
bool is_safe_output_name(std::string_view name);

/// out/<scenario.name>, relative to the working directory. Throws ScenarioError naming
/// scenario.source and the key `name` (the message says to pass --out) when the name is not
/// safe, or when out/<name> — following the symbolic links of the parts that exist — is not
/// a folder directly inside <working directory>/out. Reads the file system (links), writes
/// nothing. Control characters of the name are shown escaped in the message.
std::filesystem::path default_output_folder(const Scenario& scenario);

}  // namespace swarm
