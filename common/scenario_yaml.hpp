#pragma once
// Writes a Scenario back as YAML that parse_scenario() reads to the identical Scenario
// (numbers in shortest round-trip form). swarm-sim sends this text in ScenarioInfo, so every
// agent flies exactly the parameters the sim integrates, overrides included.

#include <string>

#include "common/scenario.hpp"

namespace swarm {

/// YAML text of `scenario`; parse_scenario(to_yaml(s), ...) == s, field for field.
std::string scenario_to_yaml(const Scenario& scenario);

}  // namespace swarm
