#include "common/output_folder.hpp"

#include <algorithm>
#include <cstdio>
#include <string>
#include <system_error>

#include "common/scenario_yaml.hpp"

namespace swarm {
namespace {

bool allowed(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' ||
         c == '_' || c == '-';
}

/// `s` in double quotes, escaped (safe to print).
std::string shown(std::string_view s) { return yaml_quoted(s); }

}  // namespace

bool is_safe_output_name(std::string_view name) {
  if (name.empty() || name.size() > kMaxOutputNameLength) return false;
  if (name.front() == '.' || name.front() == '-') return false;
  if (name.find("..") != std::string_view::npos) return false;
  return std::all_of(name.begin(), name.end(), allowed);
}

std::filesystem::path default_output_folder(const Scenario& scenario) {
  namespace fs = std::filesystem;
  if (!is_safe_output_name(scenario.name)) {
    throw ScenarioError(scenario.source, 0, "name",
                        shown(scenario.name) +
                            " cannot name the default output folder out/<name> (allowed: 1.." +
                            std::to_string(kMaxOutputNameLength) +
                            " characters A-Z a-z 0-9 . _ -, not starting with '.' or '-', no "
                            "\"..\"); rename the scenario or pass --out DIR");
  }
  const fs::path folder = fs::path("out") / scenario.name;
  // A symbolic link out/<name> -> elsewhere would move the outputs (and the deletion of the
  // old ones) out of out/. `out` itself may be a link (e.g. to a bigger disk).
  std::error_code ec;
  const fs::path cwd = fs::current_path(ec);
  if (ec) {
    throw ScenarioError(scenario.source, 0, "name",
                        "cannot resolve out/" + scenario.name + ": " + ec.message() + "; pass --out DIR");
  }
  const fs::path root = fs::weakly_canonical(cwd / "out", ec);
  const fs::path resolved = ec ? fs::path() : fs::weakly_canonical(cwd / folder, ec);
  if (ec || resolved.parent_path() != root) {
    throw ScenarioError(scenario.source, 0, "name",
                        "out/" + scenario.name + " resolves to " + shown(resolved.string()) +
                            ", not a folder directly inside " + shown(root.string()) +
                            " (a symbolic link?); pass --out DIR");
  }
  return folder;
}

}  // namespace swarm
