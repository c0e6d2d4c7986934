#pragma once
// The scenario files of scenarios/*.yaml, embedded into the binary at build time by
// scenarios/embed_scenarios.cmake (see scenarios/CMakeLists.txt). Editing, adding or
// removing a .yaml file there regenerates the table on the next build.
//
// Most code wants the friendlier swarm::builtin_scenario_names() / builtin_scenario_text()
// / load_scenario() of common/scenario.hpp instead of this table.

#include <span>
#include <string_view>

namespace swarm::builtin {

struct BuiltinScenario {
  std::string_view name;  ///< file name without ".yaml", e.g. "paper_fig5"
  std::string_view text;  ///< the file's exact contents
};

/// Every embedded scenario, sorted by name.
std::span<const BuiltinScenario> builtin_scenarios();

}  // namespace swarm::builtin
