// libFuzzer target: the scenario loader (common/scenario.hpp) on arbitrary text.
// Input: scenario text (YAML or JSON), optionally followed by a NUL byte and `--set`
// assignments, one per line. Contract checked: parse_override and parse_scenario either
// return or throw ScenarioError — any other exception, crash or sanitizer report is a bug;
// a scenario that parses is written back by scenario_to_yaml to text that parses to a
// scenario whose YAML is the same text (the round trip swarm-sim -> ScenarioInfo -> agent).

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "common/scenario.hpp"
#include "common/scenario_yaml.hpp"

namespace {

std::vector<swarm::ParamOverride> parse_overrides(std::string_view text) {
  std::vector<swarm::ParamOverride> out;
  while (!text.empty()) {
    const std::size_t nl = text.find('\n');
    const std::string line(text.substr(0, nl));
    text = nl == std::string_view::npos ? std::string_view{} : text.substr(nl + 1);
    try {
      out.push_back(swarm::parse_override(line));
    } catch (const swarm::ScenarioError&) {
      // A malformed assignment is refused as documented; the others still apply.
    }
  }
  return out;
}

[[noreturn]] void fail(const char* what, const std::string& a, const std::string& b) {
  std::fprintf(stderr, "fuzz_scenario: %s\n--- first:\n%s\n--- second:\n%s\n", what, a.c_str(),
               b.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::size_t nul = input.find('\0');
  const std::string text(input.substr(0, nul));
  const auto overrides =
      parse_overrides(nul == std::string_view::npos ? std::string_view{} : input.substr(nul + 1));

  swarm::Scenario scenario;
  try {
    scenario = swarm::parse_scenario(text, "fuzz.yaml", overrides);
  } catch (const swarm::ScenarioError&) {
    return 0;  // the documented refusal
  }
  (void)scenario.params.gain_matrix();
  (void)scenario.params.num_steps();
  for (const auto& u : scenario.uavs) (void)swarm::initial_state(u);

  const std::string yaml = swarm::scenario_to_yaml(scenario);
  std::string again;
  try {
    again = swarm::scenario_to_yaml(swarm::parse_scenario(yaml, "fuzz-roundtrip.yaml"));
  } catch (const swarm::ScenarioError& e) {
    fail("scenario_to_yaml wrote text parse_scenario refuses", yaml, e.what());
  }
  if (again != yaml) fail("scenario_to_yaml round trip differs", yaml, again);
  return 0;
}
