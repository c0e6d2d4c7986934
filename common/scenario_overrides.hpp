#pragma once
// --set overrides (internal to the scenario loader): each `key=value` is checked against the
// parameter table (common/scenario_params.hpp) and written into the YAML tree's params
// mapping before the tree is read, so that an overridden value passes every check a written
// one does — and an error in it names the --set assignment (scenario_reader::Context).
// parse_override() (common/scenario.hpp) is defined here too.

#include <map>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "common/scenario.hpp"

namespace swarm {

/// Writes every override into root.params; returns key path -> "key=value" of each applied
/// (one whose way is blocked by a non-mapping is left for the parser to report). Throws
/// ScenarioError for an unknown parameter or a value that is not one (file "--set").
std::map<std::string, std::string> apply_overrides(YAML::Node& root,
                                                   const std::vector<ParamOverride>& overrides);

}  // namespace swarm
