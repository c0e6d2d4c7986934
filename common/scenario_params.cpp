// The scenario parameter table (common/scenario_params.hpp) and what is derived from it
// without YAML: key lists, value text, the markdown reference.

#include "common/scenario_params.hpp"

#include <algorithm>
#include <charconv>

namespace swarm {
namespace {

template <typename E, std::size_t N>
std::size_t index_of(const E (&values)[N], E v) {
  return static_cast<std::size_t>(std::find(values, values + N, v) - values);
}

constexpr std::string_view kRepulsionNames[] = {"none", "gaussian3d", "altitude"};
constexpr RepulsionProfile kRepulsionValues[] = {
    RepulsionProfile::kNone, RepulsionProfile::kGaussian3d, RepulsionProfile::kAltitude};
constexpr std::string_view kPsiModeNames[] = {"paper", "antisymmetric"};
constexpr PsiMode kPsiModeValues[] = {PsiMode::kPaper, PsiMode::kAntisymmetric};
constexpr std::string_view kAssignmentNames[] = {"greedy", "optimal"};
constexpr AssignmentMethod kAssignmentValues[] = {AssignmentMethod::kGreedy,
                                                  AssignmentMethod::kOptimal};

const ChoiceAccess kRepulsionChoice{
    kRepulsionNames,
    [](const ScenarioParams& p) { return index_of(kRepulsionValues, p.repulsion); },
    [](ScenarioParams& p, std::size_t i) { p.repulsion = kRepulsionValues[i]; }};
const ChoiceAccess kPsiModeChoice{
    kPsiModeNames, [](const ScenarioParams& p) { return index_of(kPsiModeValues, p.psi_mode); },
    [](ScenarioParams& p, std::size_t i) { p.psi_mode = kPsiModeValues[i]; }};
const ChoiceAccess kAssignmentChoice{
    kAssignmentNames,
    [](const ScenarioParams& p) { return index_of(kAssignmentValues, p.assignment); },
    [](ScenarioParams& p, std::size_t i) { p.assignment = kAssignmentValues[i]; }};

using P = ScenarioParams;
using T = ParamType;
using R = ParamRule;

// Order matters: it is the order of parsing and checking (so which error comes first), of
// the YAML writer and of the reference. Rows of one nested group (D.l, D.w) are adjacent.
const ParamDescriptor kTable[] = {
    {.key = "m", .unit = "kg", .rule = R::kPositive, .description = "vehicle mass",
     .number = &P::m},
    {.key = "J", .unit = "kg m^2", .rule = R::kPositive,
     .description = "yaw moment of inertia", .number = &P::J},
    {.key = "phi_deg", .unit = "deg", .rule = R::kOpenRange, .lo = 0.0, .hi = 90.0,
     .description = "sensor depression angle φ (the footprint lies L = rz·cot φ ahead)",
     .number = &P::phi_deg},
    {.key = "k1", .unit = "1/s", .rule = R::kPositive, .description = "output error gain",
     .number = &P::k1},
    {.key = "k2", .unit = "1/s", .rule = R::kPositive,
     .why = ", so that K = -k2 I is Hurwitz",
     .description = "error-dynamics gain: K = −k2·I unless `K` is given", .number = &P::k2},
    {.key = "K", .type = T::kMatrix3, .rule = R::kHurwitz,
     .description = "explicit error-dynamics gain (3 rows of 3), replaces −k2·I; "
                    "`--set K=` takes 9 numbers, row-major",
     .matrix3 = &P::K},
    {.key = "repulsion", .type = T::kChoice,
     .description = "repulsion profile between neighbours", .choice = &kRepulsionChoice},
    {.key = "kappa", .unit = "1/s^2", .rule = R::kNonNegative, .description = "repulsion gain κ",
     .number = &P::kappa},
    {.key = "rs", .unit = "m", .rule = R::kPositive,
     .description = "repulsion length scale (the Gaussian is cut at 9·rs)", .number = &P::rs},
    {.key = "psi", .type = T::kVector3, .unit = "m",
     .description = "Ψ offset [x, y, z]; `--set psi=` takes `1,1,1` or `[1,1,1]`",
     .vector3 = &P::psi},
    {.key = "psi_mode", .type = T::kChoice,
     .description = "how Ψ enters the error dynamics (MODEL.md §4)", .choice = &kPsiModeChoice},
    {.key = "S", .unit = "m", .rule = R::kNonNegative,
     .description = "altitude-profile neighbour range", .number = &P::S},
    {.key = "dt", .unit = "s", .rule = R::kPositive, .also = "t_end / dt whole (see t_end)",
     .description = "time step (controls held over it, RK4)", .number = &P::dt},
    {.key = "t_end", .unit = "s", .rule = R::kPositive,
     .also = "a whole number of steps of dt (to 1e-9 relative), at most 1e12 steps",
     .description = "duration: ticks k = 0 … round(t_end / dt)", .number = &P::t_end},
    {.key = "altitude", .unit = "m", .also = "> rz_min",
     .description = "default commanded altitude (a UAV's `altitude_cmd`)",
     .number = &P::altitude},
    {.key = "D.l", .unit = "m", .rule = R::kPositive,
     .description = "search area D: extent in x around the targets' centroid",
     .number = &P::D_l},
    {.key = "D.w", .unit = "m", .rule = R::kPositive,
     .description = "search area D: extent in y around the targets' centroid",
     .number = &P::D_w},
    {.key = "collision_radius", .unit = "m", .rule = R::kNonNegative,
     .description = "bodies closer than this count as a collision (summary.json)",
     .number = &P::collision_radius},
    {.key = "rz_min", .unit = "m", .rule = R::kNonNegative,
     .also = "< altitude and < every UAV's z and altitude_cmd",
     .description = "altitude floor: at or below it a vehicle faults",
     .number = &P::rz_min},
    {.key = "converge_tol", .unit = "m", .rule = R::kPositive,
     .description = "footprint-to-reference distance counted as converged",
     .number = &P::converge_tol},
    {.key = "assignment", .type = T::kChoice, .description = "target assignment method",
     .choice = &kAssignmentChoice},
    {.key = "failsafe.timeout", .unit = "s", .rule = R::kPositive,
     .description = "T_fs: time without a control reaching the vehicle before its safe law "
                    "(MODEL.md §8)",
     .number = &P::failsafe_timeout},
    {.key = "failsafe.k_v", .unit = "1/s", .rule = R::kNonNegative,
     .description = "safe law: planar speed damping, u1 = −m k_v v", .number = &P::failsafe_kv},
    {.key = "failsafe.k_omega", .unit = "1/s", .rule = R::kNonNegative,
     .description = "safe law: yaw rate damping, u2 = −J k_omega ω",
     .number = &P::failsafe_komega},
    {.key = "failsafe.k_z", .unit = "1/s^2", .rule = R::kNonNegative,
     .description = "altitude hold stiffness, u3 = −k_z (rz − altitude_cmd) − d_z vz",
     .number = &P::failsafe_kz},
    {.key = "failsafe.d_z", .unit = "1/s", .rule = R::kNonNegative,
     .description = "altitude hold climb-rate damping", .number = &P::failsafe_dz},
    {.key = "row_age_limit", .unit = "s", .rule = R::kNonNegative,
     .also = ">= links.delay_ticks · dt",
     .description = "age rule: another UAV's newest row / pose is used up to round(this / dt) "
                    "ticks old, then it is out of the table (MODEL.md §9)",
     .number = &P::row_age_limit},
    {.key = "limits.v_min", .type = T::kOptionalNumber, .unit = "m/s",
     .also = "<= limits.v_max; <= 0 with obstacles",
     .description = "speed band: lowest planar speed (MODEL.md §11); unset: unbounded. "
                    "Every `limits.*` key is the swarm-wide default: a UAV's own `limits:` "
                    "overrides it for that UAV",
     .optional_number = &P::limit_v_min},
    {.key = "limits.v_max", .type = T::kOptionalNumber, .unit = "m/s", .rule = R::kPositive,
     .description = "speed band: highest planar speed", .optional_number = &P::limit_v_max},
    {.key = "limits.omega_max", .type = T::kOptionalNumber, .unit = "rad/s",
     .rule = R::kPositive, .description = "turn-rate bound: −omega_max ≤ ω ≤ omega_max",
     .optional_number = &P::limit_omega_max},
    {.key = "limits.vz_max", .type = T::kOptionalNumber, .unit = "m/s", .rule = R::kPositive,
     .description = "climb-rate bound: −vz_max ≤ vz ≤ vz_max", .optional_number = &P::limit_vz_max},
    {.key = "limits.u1_max", .type = T::kOptionalNumber, .unit = "N", .rule = R::kPositive,
     .also = "set with obstacles", .description = "thrust bound: −u1_max ≤ u1 ≤ u1_max",
     .optional_number = &P::limit_u1_max},
    {.key = "limits.u2_max", .type = T::kOptionalNumber, .unit = "N m", .rule = R::kPositive,
     .description = "yaw torque bound: −u2_max ≤ u2 ≤ u2_max", .optional_number = &P::limit_u2_max},
    {.key = "limits.u3_max", .type = T::kOptionalNumber, .unit = "m/s^2", .rule = R::kPositive,
     .also = "set with obstacles", .description = "vertical acceleration bound: −u3_max ≤ u3 ≤ u3_max",
     .optional_number = &P::limit_u3_max},
    {.key = "limits.governor", .type = T::kOptionalNumber, .rule = R::kLeftOpenRange, .lo = 0.0,
     .hi = 1.0,
     .description = "η of the error governor: the footprint's terminal speed is η·v_max "
                    "(η·vz_max climbing); unset: 0.8",
     .optional_number = &P::limit_governor},
    {.key = "obstacle.kappa", .unit = "1/s^2", .rule = R::kNonNegative,
     .description = "obstacle repulsion gain κ_o (MODEL.md §12)", .number = &P::obstacle_kappa},
    {.key = "obstacle.rs", .unit = "m", .rule = R::kPositive,
     .description = "obstacle repulsion length scale (cut at 9·rs)", .number = &P::obstacle_rs},
    {.key = "obstacle.clearance", .unit = "m", .rule = R::kNonNegative,
     .description = "clearance of an obstacle that states none", .number = &P::obstacle_clearance},
    {.key = "stuck.time", .unit = "s", .rule = R::kPositive,
     .description = "a UAV whose error to its reference makes no progress this long is "
                    "`stuck` (MODEL.md §12.4)",
     .number = &P::stuck_time},
    {.key = "stuck.progress", .unit = "m", .rule = R::kPositive,
     .description = "progress: the footprint error falls this far below its best since the "
                    "last progress",
     .number = &P::stuck_progress},
};

std::string_view type_text(ParamType t) {
  switch (t) {
    case ParamType::kNumber: return "number";
    case ParamType::kChoice: return "choice";
    case ParamType::kVector3: return "3 numbers";
    case ParamType::kMatrix3: return "3×3 numbers";
    case ParamType::kOptionalNumber: return "number";
  }
  return "";
}

std::string code(std::string_view text) {
  return text.empty() ? std::string() : "`" + std::string(text) + "`";
}

}  // namespace

std::span<const ParamDescriptor> scenario_param_table() { return kTable; }

const ParamDescriptor* find_param(std::string_view key) {
  for (const ParamDescriptor& d : kTable) {
    if (d.key == key) return &d;
  }
  return nullptr;
}

std::vector<std::string_view> param_keys_under(std::string_view parent) {
  std::vector<std::string_view> out;
  for (const ParamDescriptor& d : kTable) {
    std::string_view rest = d.key;
    if (!parent.empty()) {
      if (rest.size() <= parent.size() || rest.substr(0, parent.size()) != parent ||
          rest[parent.size()] != '.') {
        continue;
      }
      rest.remove_prefix(parent.size() + 1);
    }
    const std::string_view first = rest.substr(0, rest.find('.'));
    if (std::find(out.begin(), out.end(), first) == out.end()) out.push_back(first);
  }
  return out;
}

std::vector<std::string_view> param_override_keys() {
  std::vector<std::string_view> out;
  for (const ParamDescriptor& d : kTable) out.push_back(d.key);
  return out;
}

std::string shortest_number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string param_value_yaml(const ParamDescriptor& d, const ScenarioParams& p) {
  const auto row = [](const auto& values) {
    std::string out = "[";
    for (std::size_t i = 0; i < 3; ++i) out += (i ? ", " : "") + shortest_number(values(i));
    return out + "]";
  };
  switch (d.type) {
    case ParamType::kNumber: return shortest_number(p.*d.number);
    case ParamType::kOptionalNumber: {
      const std::optional<double>& v = p.*d.optional_number;
      return v ? shortest_number(*v) : "";
    }
    case ParamType::kChoice: return std::string(d.choice->names[d.choice->get(p)]);
    case ParamType::kVector3: {
      const std::array<double, 3>& v = p.*d.vector3;
      return row([&](std::size_t i) { return v[i]; });
    }
    case ParamType::kMatrix3: {
      const std::optional<Eigen::Matrix3d>& K = p.*d.matrix3;
      if (!K) return "";
      std::string out = "[";
      for (Eigen::Index r = 0; r < 3; ++r) {
        out += (r ? ", " : "") +
               row([&](std::size_t c) { return (*K)(r, static_cast<Eigen::Index>(c)); });
      }
      return out + "]";
    }
  }
  return "";
}

std::string param_rule_text(const ParamDescriptor& d) {
  switch (d.rule) {
    case ParamRule::kAny: break;
    case ParamRule::kPositive: return "> 0";
    case ParamRule::kNonNegative: return ">= 0";
    case ParamRule::kOpenRange:
      return "(" + shortest_number(d.lo) + ", " + shortest_number(d.hi) + ")";
    case ParamRule::kLeftOpenRange:
      return "(" + shortest_number(d.lo) + ", " + shortest_number(d.hi) + "]";
    case ParamRule::kHurwitz: return "Hurwitz";
  }
  if (d.type == ParamType::kChoice) {
    std::string out;
    for (const std::string_view name : d.choice->names) {
      out += (out.empty() ? "" : ", ") + code(name);
    }
    return out;
  }
  return "";
}

std::string param_reference_markdown() {
  const ScenarioParams defaults;
  std::string out =
      "| key | type | unit | default | valid | description |\n"
      "|---|---|---|---|---|---|\n";
  for (const ParamDescriptor& d : kTable) {
    const std::string value = param_value_yaml(d, defaults);
    std::string valid = param_rule_text(d);
    if (!d.also.empty()) valid += (valid.empty() ? "" : "; ") + std::string(d.also);
    out += "| " + code(d.key) + " | " + std::string(type_text(d.type)) + " | " +
           std::string(d.unit) + " | " + (value.empty() ? "unset" : code(value)) + " | " +
           valid + " | " + std::string(d.description) + " |\n";
  }
  return out;
}

}  // namespace swarm
