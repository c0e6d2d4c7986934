#pragma once
// The ONE table of scenario parameters (the keys under `params:`). Parsing, per-parameter
// validation, `--set` overrides, the YAML writer and the reference in docs/scenarios.md are
// all driven by it: adding a parameter is one ScenarioParams member plus one table row.
// Cross-parameter checks (altitude > rz_min, t_end a whole number of dt steps) live in the
// loader; each row's `also` states them for the reference.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "common/scenario.hpp"

namespace swarm {

/// How a parameter is spelled in YAML.
enum class ParamType {
  kNumber,   ///< a finite number
  kChoice,   ///< one of a fixed list of names
  kVector3,  ///< 3 numbers [x, y, z]
  kMatrix3,  ///< 3 rows of 3 numbers; optional (absent = not set)
  kOptionalNumber,  ///< a finite number; optional (absent = not set)
};

/// The check of one value on its own.
enum class ParamRule {
  kAny,          ///< any finite value
  kPositive,     ///< > 0
  kNonNegative,  ///< >= 0
  kOpenRange,    ///< lo < value < hi
  kLeftOpenRange,  ///< lo < value <= hi
  kHurwitz,      ///< every eigenvalue with a negative real part
};

/// Access to a kChoice member: the names (in enum order) and get/set by index into them.
struct ChoiceAccess {
  std::span<const std::string_view> names;
  std::size_t (*get)(const ScenarioParams&);
  void (*set)(ScenarioParams&, std::size_t index);
};

/// One parameter. `key` is its name for `--set` and its path under `params:`; a dotted key
/// ("D.l") is nested: `D: {l: ...}`. Exactly the member of `type` is set: `number`,
/// `choice`, `vector3` or `matrix3`.
struct ParamDescriptor {
  std::string_view key = {};
  ParamType type = ParamType::kNumber;
  std::string_view unit = {};  ///< "m", "1/s^2", ...; "" when dimensionless or not a number
  ParamRule rule = ParamRule::kAny;
  double lo = 0.0, hi = 0.0;  ///< kOpenRange / kLeftOpenRange bounds
  std::string_view why = {};   ///< appended to the rule's error message (", so that ...")
  std::string_view also = {};  ///< cross-checks with other parameters, for the reference
  std::string_view description = {};
  double ScenarioParams::* number = nullptr;
  const ChoiceAccess* choice = nullptr;
  std::array<double, 3> ScenarioParams::* vector3 = nullptr;
  std::optional<Eigen::Matrix3d> ScenarioParams::* matrix3 = nullptr;
  std::optional<double> ScenarioParams::* optional_number = nullptr;
};

/// Every parameter, in the order they are parsed, checked, written and documented.
std::span<const ParamDescriptor> scenario_param_table();

/// The row of `key` ("kappa", "D.l"), or nullptr.
const ParamDescriptor* find_param(std::string_view key);

/// The keys that may appear directly under `parent` ("" = under `params:`, "D" = under
/// `params.D`), in table order, each once: {"m", "J", ..., "D", ...} and {"l", "w"}.
std::vector<std::string_view> param_keys_under(std::string_view parent);

/// Every table key, as accepted by `--set`.
std::vector<std::string_view> param_override_keys();

/// The shortest decimal text that reads back as exactly `v` (std::to_chars).
std::string shortest_number(double v);

/// `d`'s value in `p` as YAML flow text ("2", "gaussian3d", "[1, 1, 1]",
/// "[[-1, 0, 0], ...]"), or "" for an unset kMatrix3 or kOptionalNumber.
std::string param_value_yaml(const ParamDescriptor& d, const ScenarioParams& p);

/// The rule as text for the reference and for error messages: "> 0", ">= 0", "(0, 90)",
/// "Hurwitz", "one of none, gaussian3d, altitude", "" for kAny.
std::string param_rule_text(const ParamDescriptor& d);

/// The reference table (markdown): key, type, unit, default (from ScenarioParams{}),
/// valid values, description. docs/scenarios.md holds exactly this text between
/// `<!-- params:begin -->` and `<!-- params:end -->` (a unit test checks it).
std::string param_reference_markdown();

}  // namespace swarm
