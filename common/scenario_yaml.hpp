#pragma once
// Writes a Scenario back as YAML that parse_scenario() reads to the identical Scenario
// (numbers in shortest round-trip form). swarm-sim sends this text in ScenarioInfo, so every
// agent flies exactly the parameters the sim integrates, overrides included.

#include <string>
#include <string_view>

#include "common/scenario.hpp"

namespace swarm {

/// YAML text of `scenario`; parse_scenario(to_yaml(s), ...) == s, field for field.
std::string scenario_to_yaml(const Scenario& scenario);

/// `text` as a YAML double-quoted scalar (also JSON string syntax): quote and backslash
/// escaped, control bytes (and DEL) as \xNN. Safe to print and to write into YAML.
std::string yaml_quoted(std::string_view text);

}  // namespace swarm
