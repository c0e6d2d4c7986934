// Scenario loader: YAML/JSON text -> validated Scenario. See common/scenario.hpp and
// docs/scenarios.md for the format and the list of checks; the parameters are read, checked
// and overridden row by row from the table of common/scenario_params.hpp.

#include "common/scenario.hpp"

#include "common/limits.hpp"

#include <numbers>

#include <yaml-cpp/yaml.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <span>
#include <string_view>
#include <system_error>

#include "common/obstacle_geometry.hpp"
#include "common/scenario_params.hpp"
#include "common/scenario_overrides.hpp"
#include "common/scenario_reader.hpp"
#include "common/vehicle_limits.hpp"
#include "scenarios/builtin_scenarios.hpp"

namespace swarm {

// ---------------------------------------------------------------------------------------
// Small public pieces
// ---------------------------------------------------------------------------------------

namespace {

// A number as %g writes it, shortest round trip (0.0001, not shortest_number's 1e-04).
std::string general_number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general);
  return std::string(buf, r.ptr);
}

std::string format_error(const std::string& file, int line, const std::string& key,
                         const std::string& message) {
  std::string out = file + ":" + std::to_string(line) + ": ";
  if (!key.empty()) out += key + ": ";
  out += message;
  return out;
}

}  // namespace

ScenarioError::ScenarioError(std::string file, int line, std::string key,
                             const std::string& message)
    : std::runtime_error(format_error(file, line, key, message)),
      file_(std::move(file)),
      line_(line),
      key_(std::move(key)) {}

Eigen::Matrix3d ScenarioParams::gain_matrix() const {
  if (K) return *K;
  return -k2 * Eigen::Matrix3d::Identity();
}

std::int64_t ScenarioParams::num_steps() const {
  return static_cast<std::int64_t>(std::llround(t_end / dt));
}

std::string_view to_string(RepulsionProfile p) {
  switch (p) {
    case RepulsionProfile::kNone: return "none";
    case RepulsionProfile::kGaussian3d: return "gaussian3d";
    case RepulsionProfile::kAltitude: return "altitude";
  }
  return "unknown";
}

std::string_view to_string(PsiMode p) {
  switch (p) {
    case PsiMode::kPaper: return "paper";
    case PsiMode::kAntisymmetric: return "antisymmetric";
  }
  return "unknown";
}

namespace {

using namespace scenario_reader;  // Field, Context, MapReader, ... (common/scenario_reader.hpp)

// ---------------------------------------------------------------------------------------
// Keys
// ---------------------------------------------------------------------------------------

// The keys under `params:` come from the parameter table (common/scenario_params.hpp).
constexpr std::string_view kTopKeys[] = {"name", "description", "params", "uavs", "targets",
                                         "links", "obstacles"};
constexpr std::string_view kLinkKeys[] = {"loss", "delay_ticks", "range_m", "seed"};
constexpr std::string_view kUavKeys[] = {"id", "x",  "y",     "z",  "theta_deg",
                                         "v",  "omega", "vz", "altitude_cmd", "limits"};
constexpr std::string_view kTargetKeys[] = {"id", "x", "y", "z", "motion"};
constexpr std::string_view kMotionKeys[] = {"type", "vx", "vy", "radius", "omega", "phase_deg"};
constexpr std::string_view kStaticKeys[] = {"type"};
constexpr std::string_view kConstantVelocityKeys[] = {"type", "vx", "vy"};
constexpr std::string_view kCircleKeys[] = {"type", "radius", "omega", "phase_deg"};

// ---------------------------------------------------------------------------------------
// Parameters
// ---------------------------------------------------------------------------------------

constexpr std::pair<std::string_view, TargetMotionSpec::Type> kMotionNames[] = {
    {"static", TargetMotionSpec::Type::kStatic},
    {"constant_velocity", TargetMotionSpec::Type::kConstantVelocity},
    {"circle", TargetMotionSpec::Type::kCircle}};

/// The parameters, plus where each given one is (for error messages).
struct ParsedParams {
  ScenarioParams params;
  std::map<std::string, Field, std::less<>> fields;  ///< by name under params ("D.l", ...)
  Field params_field;                                ///< the params mapping itself

  /// The field of `name`, or (not given) a stand-in at the params mapping.
  Field at(std::string_view name) const {
    if (auto it = fields.find(name); it != fields.end()) return it->second;
    return Field{YAML::Node(), "params." + std::string(name), params_field.line};
  }
  bool given(std::string_view name) const { return fields.find(name) != fields.end(); }
};

std::vector<double> number_list(const Context& ctx, const Field& f, std::size_t n,
                                std::string_view what) {
  if (!f.node.IsSequence() || f.node.size() != n) {
    std::string got = describe(f.node);
    if (f.node.IsSequence()) {
      got = std::to_string(f.node.size()) + (f.node.size() == 1 ? " item" : " items");
    }
    ctx.fail(f, "expected " + std::string(what) + ", got " + got);
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < n; ++i) out.push_back(ctx.number(element(f, i)));
  return out;
}

Eigen::Matrix3d parse_matrix(const Context& ctx, const Field& f) {
  constexpr std::string_view what = "3 rows of 3 numbers, e.g. [[-1, 0, 0], [0, -1, 0], [0, 0, -1]]";
  if (!f.node.IsSequence() || f.node.size() != 3) {
    std::string got = describe(f.node);
    if (f.node.IsSequence()) {
      got = std::to_string(f.node.size()) + (f.node.size() == 1 ? " row" : " rows");
    }
    ctx.fail(f, "expected " + std::string(what) + ", got " + got);
  }
  Eigen::Matrix3d K;
  for (std::size_t r = 0; r < 3; ++r) {
    const auto row = number_list(ctx, element(f, r), 3, "a row of 3 numbers");
    for (std::size_t c = 0; c < 3; ++c) {
      K(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = row[c];
    }
  }
  return K;
}

// Out of line: inlined, GCC 12 misreads the member pointer's target (-Wstringop-overflow).
[[gnu::noinline]] void set_optional(std::optional<double>& slot, double value) { slot = value; }

void read_param(const Context& ctx, const ParamDescriptor& d, const Field& f,
                ScenarioParams& p) {
  switch (d.type) {
    case ParamType::kNumber: p.*d.number = ctx.number(f); break;
    case ParamType::kChoice: d.choice->set(p, ctx.choice(f, d.choice->names)); break;
    case ParamType::kVector3: {
      const auto v = number_list(ctx, f, 3, "3 numbers [x, y, z]");
      p.*d.vector3 = {v[0], v[1], v[2]};
      break;
    }
    case ParamType::kMatrix3: p.*d.matrix3 = parse_matrix(ctx, f); break;
    case ParamType::kOptionalNumber: set_optional(p.*d.optional_number, ctx.number(f)); break;
  }
}

/// Nested parameter mappings already read (and their keys checked), by parent key ("D").
using Groups = std::map<std::string, MapReader, std::less<>>;

/// The field of table key `key` ("kappa", "D.l") if the file gives it. A nested key's
/// parent mapping is read the first time one of its keys is asked for (one level only).
std::optional<Field> given_field(const Context& ctx, const MapReader& top, Groups& groups,
                                 std::string_view key) {
  const std::size_t dot = key.find('.');
  if (dot == std::string_view::npos) return top.get(key);
  const std::string_view parent = key.substr(0, dot);
  auto it = groups.find(parent);
  if (it == groups.end()) {
    const std::optional<Field> pf = top.get(parent);
    if (!pf) return std::nullopt;
    const std::vector<std::string_view> keys = param_keys_under(parent);
    it = groups.emplace(std::string(parent), MapReader(ctx, *pf, keys, join(keys, " and ")))
             .first;
  }
  return it->second.get(key.substr(dot + 1));
}

/// Every parameter of the table that the `params:` mapping gives, in table order.
ParsedParams parse_params(const Context& ctx, const std::optional<Field>& field) {
  ParsedParams out;
  if (!field) return out;
  out.params_field = *field;
  if (field->node.IsNull()) return out;  // "params:" with nothing under it: all defaults

  const MapReader top(ctx, *field, param_keys_under(""), "parameters");
  for (const auto& [name, f] : top.entries()) out.fields.emplace(name, f);
  Groups groups;
  for (const ParamDescriptor& d : scenario_param_table()) {
    if (const std::optional<Field> f = given_field(ctx, top, groups, d.key)) {
      read_param(ctx, d, *f, out.params);
      out.fields.emplace(std::string(d.key), *f);
    }
  }
  return out;
}

/// Picks which of two fields to blame for a cross-check: one set by --set first, then one
/// written in the file, then `a`.
Field blame(const Context& ctx, const ParsedParams& pp, std::string_view a, std::string_view b) {
  const Field fa = pp.at(a), fb = pp.at(b);
  if (ctx.overridden(fa)) return fa;
  if (ctx.overridden(fb)) return fb;
  if (pp.given(a)) return fa;
  if (pp.given(b)) return fb;
  return fa;
}

void check_hurwitz(const Context& ctx, const Field& f, const Eigen::Matrix3d& K) {
  const Eigen::EigenSolver<Eigen::Matrix3d> solver(K, /*computeEigenvectors=*/false);
  if (solver.info() != Eigen::Success) ctx.fail(f, "eigenvalues could not be computed");
  const Eigen::Vector3cd ev = solver.eigenvalues();
  std::string list;
  bool hurwitz = true;
  for (Eigen::Index i = 0; i < 3; ++i) {
    const std::complex<double> l = ev(i);
    if (!(l.real() < 0.0)) hurwitz = false;
    if (i > 0) list += ", ";
    list += shortest_number(l.real());
    if (l.imag() != 0.0) {
      list += (l.imag() > 0 ? "+" : "-") + shortest_number(std::abs(l.imag())) + "i";
    }
  }
  if (!hurwitz) {
    ctx.fail(f, "must be Hurwitz (every eigenvalue with a negative real part); eigenvalues are " +
                    list);
  }
}

void check_number_rule(const Context& ctx, const Field& f, const ParamDescriptor& d, double v);

/// The check of `d`'s rule on its value alone, e.g. "must be > 0 kg, got 0".
void check_rule(const Context& ctx, const ParsedParams& pp, const ParamDescriptor& d) {
  const ScenarioParams& p = pp.params;
  if (d.rule == ParamRule::kAny) return;
  if (d.rule == ParamRule::kHurwitz) {
    if (const auto& K = p.*d.matrix3) check_hurwitz(ctx, pp.at(d.key), *K);
    return;
  }
  if (d.type == ParamType::kOptionalNumber && !(p.*d.optional_number)) return;
  const double v = d.type == ParamType::kOptionalNumber ? *(p.*d.optional_number) : p.*d.number;
  check_number_rule(ctx, pp.at(d.key), d, v);
}

/// The check of number rule `d.rule` (not kAny, not kHurwitz) on value v given at f.
void check_number_rule(const Context& ctx, const Field& f, const ParamDescriptor& d, double v) {
  if (d.rule == ParamRule::kAny || d.rule == ParamRule::kHurwitz) return;
  const bool ok = d.rule == ParamRule::kPositive         ? v > 0.0
                  : d.rule == ParamRule::kNonNegative    ? v >= 0.0
                  : d.rule == ParamRule::kLeftOpenRange  ? (v > d.lo && v <= d.hi)
                                                         : (v > d.lo && v < d.hi);
  if (ok) return;
  const std::string unit = d.unit == "deg" ? "degrees" : std::string(d.unit);
  const bool range = d.rule == ParamRule::kOpenRange || d.rule == ParamRule::kLeftOpenRange;
  ctx.fail(f, std::string(range ? "must lie in " : "must be ") +
                             param_rule_text(d) + (unit.empty() ? "" : " " + unit) +
                             std::string(d.why) + ", got " + shortest_number(v));
}

/// The run-size limits of common/limits.hpp: dt >= kMinDt, round(t_end / dt) + 1 <= kMaxTicks.
void check_run_limits(const Context& ctx, const ParsedParams& pp) {
  const ScenarioParams& p = pp.params;
  if (p.dt < limits::kMinDt) {
    ctx.fail(pp.at("dt"), "must be at least " + general_number(limits::kMinDt) +
                              " s (the smallest time step), got " + general_number(p.dt));
  }
  const double ticks = std::round(p.t_end / p.dt) + 1.0;
  if (!(ticks <= static_cast<double>(limits::kMaxTicks))) {
    ctx.fail(pp.at("t_end"), "t_end / dt = " + shortest_number(p.t_end / p.dt) +
                                 " steps is too many: a run has at most " +
                                 std::to_string(limits::kMaxTicks) + " ticks");
  }
}

/// Every row's own rule in table order, then the checks that involve two parameters.
void validate_params(const Context& ctx, const ParsedParams& pp) {
  const ScenarioParams& p = pp.params;
  const auto got = [](double v) { return ", got " + shortest_number(v); };
  for (const ParamDescriptor& d : scenario_param_table()) check_rule(ctx, pp, d);
  check_run_limits(ctx, pp);

  if (!(p.altitude > p.rz_min)) {
    const Field f = blame(ctx, pp, "altitude", "rz_min");
    if (f.path == "params.rz_min") {
      ctx.fail(f, "must be below the commanded altitude " + shortest_number(p.altitude) +
                      " m" + got(p.rz_min));
    }
    ctx.fail(f, "must be above rz_min = " + shortest_number(p.rz_min) + " m" + got(p.altitude));
  }

  const double ratio = p.t_end / p.dt;
  const double steps = std::round(ratio);
  if (!(ratio <= 1e12)) {
    ctx.fail(blame(ctx, pp, "t_end", "dt"),
             "t_end / dt = " + shortest_number(ratio) + " steps is too many (at most 1e12)");
  }
  if (steps < 1.0 || std::abs(ratio - steps) > 1e-9 * ratio) {
    ctx.fail(blame(ctx, pp, "t_end", "dt"),
             "t_end = " + shortest_number(p.t_end) + " s must be a whole number of steps of dt = " +
                 shortest_number(p.dt) + " s (t_end / dt = " + shortest_number(ratio) + ")");
  }
}

// ---------------------------------------------------------------------------------------
// UAVs and targets
// ---------------------------------------------------------------------------------------

/// The list under `key`: a non-empty sequence.
Field require_list(const Context& ctx, const MapReader& root, std::string_view key,
                   std::string_view one, std::string_view many) {
  const Field f = root.require(key);
  if (!f.node.IsSequence()) {
    ctx.fail(f, "expected a sequence of " + std::string(many) + ", got " + describe(f.node));
  }
  if (f.node.size() == 0) ctx.fail(f, "must list at least one " + std::string(one));
  return f;
}

/// One UAV as written (file order), for the checks after parsing: its mapping, its resolved
/// limits (VehicleLimits::for_uav) and where its own `limits:` keys are.
struct UavSource {
  Field self;
  UavSpec spec;
  VehicleLimits limits;
  std::map<std::string, Field, std::less<>> limit_fields;  ///< by key ("v_max")

  /// The field of its own limits.KEY, or nullptr when params.limits gives that value.
  const Field* own(std::string_view key) const {
    const auto it = limit_fields.find(key);
    return it == limit_fields.end() ? nullptr : &it->second;
  }
};

/// A UAV's `limits:` mapping: the keys of params.limits, each with its table row's rule.
UavLimitSpec parse_uav_limits(const Context& ctx, const Field& f, UavSource& src) {
  static const std::vector<std::string_view> keys = param_keys_under("limits");
  const MapReader m(ctx, f, keys, "limits (" + join(keys) + ")");
  UavLimitSpec out;
  for (const LimitKey& k : limit_keys()) {
    const std::optional<Field> kf = m.get(k.key);
    if (!kf) continue;
    const double v = ctx.number(*kf);
    const ParamDescriptor* d = find_param("limits." + std::string(k.key));
    if (d != nullptr) check_number_rule(ctx, *kf, *d, v);
    set_optional(out.*k.member, v);
    src.limit_fields.emplace(std::string(k.key), *kf);
  }
  return out;
}

/// The resolved speed band of a UAV with its own v_min or v_max is not empty.
void check_uav_band(const Context& ctx, const UavSource& src) {
  const VehicleLimits& l = src.limits;
  const Field* v_min = src.own("v_min");
  const Field* v_max = src.own("v_max");
  if ((v_min == nullptr && v_max == nullptr) || l.v_min <= l.v_max) return;
  ctx.fail(v_min != nullptr ? *v_min : *v_max,
           "the speed band is empty: v_min = " + shortest_number(l.v_min) + " m/s" +
               (v_min == nullptr ? " (params.limits)" : "") + " exceeds v_max = " +
               shortest_number(l.v_max) + " m/s" + (v_max == nullptr ? " (params.limits)" : ""));
}

std::vector<UavSpec> parse_uavs(const Context& ctx, const MapReader& root,
                                const ScenarioParams& p, std::vector<UavSource>& sources) {
  const Field list = require_list(ctx, root, "uavs", "UAV", "UAVs");
  std::vector<UavSpec> uavs;
  std::map<int, Field> ids;
  sources.clear();
  sources.reserve(list.node.size());
  for (std::size_t i = 0; i < list.node.size(); ++i) {
    UavSource src;
    src.self = element(list, i);
    const MapReader m(ctx, src.self, kUavKeys, "UAV fields");
    UavSpec u;
    const Field id = m.require("id");
    u.id = ctx.integer(id);
    u.x = ctx.number(m.require("x"));
    u.y = ctx.number(m.require("y"));
    const Field z = m.require("z");
    u.z = ctx.number(z);
    if (auto f = m.get("theta_deg")) u.theta_deg = ctx.number(*f);
    if (auto f = m.get("v")) u.v = ctx.number(*f);
    if (auto f = m.get("omega")) u.omega = ctx.number(*f);
    if (auto f = m.get("vz")) u.vz = ctx.number(*f);
    u.altitude_cmd = p.altitude;
    if (auto f = m.get("altitude_cmd")) {
      u.altitude_cmd = ctx.number(*f);
      if (!(u.altitude_cmd > p.rz_min)) {
        ctx.fail(*f, "commanded altitude must be above rz_min = " + shortest_number(p.rz_min) +
                         " m, got " + shortest_number(u.altitude_cmd));
      }
    }
    if (!(u.z > p.rz_min)) {
      ctx.fail(z, "starting altitude must be above rz_min = " + shortest_number(p.rz_min) +
                      " m, got " + shortest_number(u.z));
    }
    if (auto [it, fresh] = ids.emplace(u.id, id); !fresh) {
      ctx.fail(id, "duplicate UAV id " + std::to_string(u.id) + " (also used by " +
                       it->second.path.substr(0, it->second.path.rfind('.')) + " on line " +
                       std::to_string(it->second.line) + ")");
    }
    if (auto f = m.get("limits")) u.limits = parse_uav_limits(ctx, *f, src);
    src.spec = u;
    src.limits = VehicleLimits::for_uav(p, u);
    check_uav_band(ctx, src);
    uavs.push_back(u);
    sources.push_back(std::move(src));
  }
  std::stable_sort(uavs.begin(), uavs.end(),
                   [](const UavSpec& a, const UavSpec& b) { return a.id < b.id; });
  return uavs;
}

TargetMotionSpec parse_motion(const Context& ctx, const Field& field) {
  const MapReader m(ctx, field, kMotionKeys, "motion fields");
  TargetMotionSpec motion;
  motion.type = ctx.enumeration<TargetMotionSpec::Type>(m.require("type"), kMotionNames);
  std::span<const std::string_view> allowed;
  std::string_view type_name;
  switch (motion.type) {
    case TargetMotionSpec::Type::kStatic:
      allowed = kStaticKeys;
      type_name = "static";
      break;
    case TargetMotionSpec::Type::kConstantVelocity:
      allowed = kConstantVelocityKeys;
      type_name = "constant_velocity";
      break;
    case TargetMotionSpec::Type::kCircle:
      allowed = kCircleKeys;
      type_name = "circle";
      break;
  }
  for (const auto& [name, f] : m.entries()) {
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
      ctx.fail(f, "'" + name + "' does not apply to motion type " + std::string(type_name) +
                      " (its keys: " + join(allowed) + ")");
    }
  }
  switch (motion.type) {
    case TargetMotionSpec::Type::kStatic: break;
    case TargetMotionSpec::Type::kConstantVelocity:
      if (auto f = m.get("vx")) motion.vx = ctx.number(*f);
      if (auto f = m.get("vy")) motion.vy = ctx.number(*f);
      break;
    case TargetMotionSpec::Type::kCircle: {
      const Field radius = m.require("radius");
      motion.radius = ctx.number(radius);
      if (!(motion.radius >= 0.0)) {
        ctx.fail(radius, "circle radius must be >= 0 m, got " + shortest_number(motion.radius));
      }
      motion.omega = ctx.number(m.require("omega"));
      if (auto f = m.get("phase_deg")) motion.phase_deg = ctx.number(*f);
      break;
    }
  }
  return motion;
}

std::vector<TargetSpec> parse_targets(const Context& ctx, const MapReader& root) {
  const Field list = require_list(ctx, root, "targets", "target", "targets");
  std::vector<TargetSpec> targets;
  std::map<int, Field> ids;
  for (std::size_t i = 0; i < list.node.size(); ++i) {
    const MapReader m(ctx, element(list, i), kTargetKeys, "target fields");
    TargetSpec t;
    const Field id = m.require("id");
    t.id = ctx.integer(id);
    t.x = ctx.number(m.require("x"));
    t.y = ctx.number(m.require("y"));
    if (auto f = m.get("z")) t.z = ctx.number(*f);
    if (auto f = m.get("motion")) t.motion = parse_motion(ctx, *f);
    if (auto [it, fresh] = ids.emplace(t.id, id); !fresh) {
      ctx.fail(id, "duplicate target id " + std::to_string(t.id) + " (also used by " +
                       it->second.path.substr(0, it->second.path.rfind('.')) + " on line " +
                       std::to_string(it->second.line) + ")");
    }
    targets.push_back(t);
  }
  std::stable_sort(targets.begin(), targets.end(),
                   [](const TargetSpec& a, const TargetSpec& b) { return a.id < b.id; });
  return targets;
}

// ---------------------------------------------------------------------------------------
// Vehicle limits and obstacles (MODEL.md §11, §12)
// ---------------------------------------------------------------------------------------

constexpr std::string_view kObstacleKeys[] = {"id",     "shape",  "x",         "y",     "z",
                                              "radius", "height", "clearance", "motion"};
constexpr std::pair<std::string_view, ObstacleSpec::Shape> kShapeNames[] = {
    {"cylinder", ObstacleSpec::Shape::kCylinder}, {"sphere", ObstacleSpec::Shape::kSphere}};

/// Cross-checks of params.limits: a non-empty speed band; the governor needs K = −k2 I (with
/// params.limits or any UAV's own limits).
void validate_limits(const Context& ctx, const ParsedParams& pp,
                     const std::vector<UavSource>& sources) {
  const ScenarioParams& p = pp.params;
  if (p.limit_v_min && p.limit_v_max && !(*p.limit_v_min <= *p.limit_v_max)) {
    ctx.fail(blame(ctx, pp, "limits.v_min", "limits.v_max"),
             "the speed band is empty: v_min = " + shortest_number(*p.limit_v_min) +
                 " m/s exceeds v_max = " + shortest_number(*p.limit_v_max) + " m/s");
  }
  if (!p.K) return;
  if (VehicleLimits::from_params(p).active) {
    ctx.fail(pp.at("K"), "the limited controller's governor (MODEL.md §11.2) is stated for "
                         "K = −k2 I: leave K out when params.limits is given");
  }
  for (const UavSource& src : sources) {
    if (!src.limits.active) continue;
    ctx.fail(pp.at("K"), "the limited controller's governor (MODEL.md §11.2) is stated for "
                         "K = −k2 I: leave K out when a UAV has limits (" + src.self.path +
                         ".limits)");
  }
}

/// Every UAV starts inside its resolved limits (file order, so the message names the UAV as
/// written).
void check_starts_in_limits(const Context& ctx, const std::vector<UavSource>& sources) {
  for (const UavSource& src : sources) {
    const VehicleLimits& l = src.limits;
    if (!l.active) continue;
    const Field& uav = src.self;
    const std::string of = src.spec.limits.any() ? uav.path + ".limits over params.limits"
                                                 : std::string("params.limits");
    const MapReader m(ctx, uav, kUavKeys, "UAV fields");
    const auto check = [&](std::string_view key, double lo, double hi, const char* what) {
      const std::optional<Field> f = m.get(key);
      const double value = f ? ctx.number(*f) : 0.0;
      if (value >= lo && value <= hi) return;
      ctx.fail(f ? *f : Field{YAML::Node(), child_path(uav.path, key), uav.line},
               std::string("initial ") + what + " " + shortest_number(value) +
                   " lies outside the band [" + shortest_number(lo) + ", " + shortest_number(hi) +
                   "] of " + of);
    };
    check("v", l.v_min, l.v_max, "speed");
    check("omega", -l.omega_max, l.omega_max, "yaw rate");
    check("vz", -l.vz_max, l.vz_max, "climb rate");
  }
}

/// What the barrier of MODEL.md §12.3 needs of every UAV's resolved limits: finite u1_max
/// and u3_max, v_min <= 0. A missing bound is blamed on params.limits (the default every
/// UAV falls back to), a v_min > 0 on where it is written.
void check_barrier_limits(const Context& ctx, const ParsedParams& pp,
                          const std::vector<UavSource>& sources) {
  // A resolved bound is infinite exactly when neither params.limits nor the UAV gives it.
  const auto lacking = [&](double VehicleLimits::* bound) -> const UavSource* {
    for (const UavSource& src : sources) {
      if (!std::isfinite(src.limits.*bound)) return &src;
    }
    return nullptr;
  };
  const auto which = [&](const UavSource* src) {
    bool own = false;
    for (const UavSource& s : sources) own = own || s.spec.limits.any();
    return own ? " (UAV " + std::to_string(src->spec.id) + " has none of its own)" : std::string();
  };
  if (const UavSource* src = lacking(&VehicleLimits::u1_max)) {
    ctx.fail(pp.at("limits.u1_max"),
             "obstacles need a thrust bound: the barrier (MODEL.md §12.3) brakes with u1_max" +
                 which(src));
  }
  if (const UavSource* src = lacking(&VehicleLimits::u3_max)) {
    ctx.fail(pp.at("limits.u3_max"), "obstacles need a vertical acceleration bound: the "
                                     "barrier (MODEL.md §12.3) brakes with u3_max" + which(src));
  }
  for (const UavSource& src : sources) {
    if (!(src.limits.v_min > 0.0)) continue;
    const Field* own = src.own("v_min");
    ctx.fail(own != nullptr ? *own : pp.at("limits.v_min"),
             "must be <= 0 m/s with obstacles (the barrier brakes to a stop), got " +
                 shortest_number(src.limits.v_min));
  }
}

/// The obstacle's state at t = 0 (a circle motion starts on its circle).
ObstacleState obstacle_at_start(const ObstacleSpec& o) {
  ObstacleState st;
  st.shape = o.shape;
  st.radius = o.radius;
  st.height = o.height;
  st.clearance = o.clearance;
  st.centre = {o.x, o.y, o.shape == ObstacleSpec::Shape::kSphere ? o.z : 0.0};
  if (o.motion.type == TargetMotionSpec::Type::kCircle) {
    const double a = o.motion.phase_deg * std::numbers::pi / 180.0;
    st.centre.x() += o.motion.radius * std::cos(a);
    st.centre.y() += o.motion.radius * std::sin(a);
  }
  return st;
}

/// No UAV starts inside an obstacle's clearance plus its own braking distance (§12.3).
void check_starts_clear(const Context& ctx, const Field& f, const ObstacleSpec& o,
                        const std::vector<UavSpec>& uavs, const ScenarioParams& p) {
  const ObstacleState st = obstacle_at_start(o);
  for (const UavSpec& u : uavs) {
    const VehicleLimits l = VehicleLimits::for_uav(p, u);
    const double h = clearance_margin(st, Eigen::Vector3d(u.x, u.y, u.z));
    const double stop =
        braking_distance(u.v, l.u1_max / p.m, p.dt) + braking_distance(u.vz, l.u3_max, p.dt);
    if (h >= stop) continue;
    ctx.fail(f, "UAV " + std::to_string(u.id) + " starts at (" + shortest_number(u.x) + ", " +
                    shortest_number(u.y) + ", " + shortest_number(u.z) + "), " +
                    shortest_number(h) + " m outside the clearance of obstacle " +
                    std::to_string(o.id) + ", less than its braking distance " +
                    shortest_number(stop) + " m (MODEL.md §12.3)");
  }
}

ObstacleSpec parse_obstacle(const Context& ctx, const Field& field, const ScenarioParams& p) {
  const MapReader m(ctx, field, kObstacleKeys, "obstacle fields");
  ObstacleSpec o;
  o.id = ctx.integer(m.require("id"));
  o.shape = ctx.enumeration<ObstacleSpec::Shape>(m.require("shape"), kShapeNames);
  const bool sphere = o.shape == ObstacleSpec::Shape::kSphere;
  if (auto f = m.get(sphere ? "height" : "z")) {
    ctx.fail(*f, sphere ? "a sphere has no height (its size is its radius)"
                        : "a cylinder stands on the ground: it has a height, not a z");
  }
  o.x = ctx.number(m.require("x"));
  o.y = ctx.number(m.require("y"));
  const auto positive = [&](std::string_view key, double& into) {
    const Field f = m.require(key);
    into = ctx.number(f);
    if (!(into > 0.0)) ctx.fail(f, "must be > 0 m, got " + shortest_number(into));
  };
  if (sphere) o.z = ctx.number(m.require("z"));
  positive("radius", o.radius);
  if (!sphere) positive("height", o.height);
  o.clearance = p.obstacle_clearance;
  if (auto f = m.get("clearance")) {
    o.clearance = ctx.number(*f);
    if (!(o.clearance >= 0.0)) ctx.fail(*f, "must be >= 0 m, got " + shortest_number(o.clearance));
  }
  if (auto f = m.get("motion")) o.motion = parse_motion(ctx, *f);
  return o;
}

/// The `obstacles:` list (may be empty), sorted by id; every start checked against each.
std::vector<ObstacleSpec> parse_obstacles(const Context& ctx, const Field& list,
                                          const ParsedParams& pp, const std::vector<UavSpec>& uavs,
                                          const std::vector<UavSource>& sources) {
  if (list.node.IsNull()) return {};
  if (!list.node.IsSequence()) {
    ctx.fail(list, "expected a sequence of obstacles, got " + describe(list.node));
  }
  if (list.node.size() > 0) check_barrier_limits(ctx, pp, sources);
  std::vector<ObstacleSpec> out;
  std::map<int, Field> ids;
  for (std::size_t i = 0; i < list.node.size(); ++i) {
    const Field f = element(list, i);
    const ObstacleSpec o = parse_obstacle(ctx, f, pp.params);
    const Field id{f.node["id"], child_path(f.path, "id"), f.line};
    if (auto [it, fresh] = ids.emplace(o.id, f); !fresh) {
      ctx.fail(id, "duplicate obstacle id " + std::to_string(o.id) + " (also used by " +
                       it->second.path + " on line " + std::to_string(it->second.line) + ")");
    }
    check_starts_clear(ctx, f, o, uavs, pp.params);
    out.push_back(o);
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const ObstacleSpec& a, const ObstacleSpec& b) { return a.id < b.id; });
  return out;
}

// ---------------------------------------------------------------------------------------
// Emulated links (MODEL.md §10)
// ---------------------------------------------------------------------------------------

/// The `links:` section; null (`links:` alone) means ideal links with the counters on.
LinkParams parse_links(const Context& ctx, const Field& field, const ScenarioParams& p) {
  LinkParams l;
  if (field.node.IsNull()) return l;
  const MapReader m(ctx, field, kLinkKeys, "link fields");
  if (auto f = m.get("loss")) {
    l.loss = ctx.number(*f);
    if (!(l.loss >= 0.0 && l.loss < 1.0)) {
      ctx.fail(*f, "loss probability must lie in [0, 1), got " + shortest_number(l.loss));
    }
  }
  if (auto f = m.get("range_m")) {
    l.range_m = ctx.number(*f);
    if (!(l.range_m > 0.0)) {
      ctx.fail(*f, "communication range must be > 0 m (leave it out for no limit), got " +
                       shortest_number(l.range_m));
    }
  }
  if (auto f = m.get("seed")) {
    const int seed = ctx.integer(*f);
    if (seed < 0) ctx.fail(*f, "must be >= 0, got " + std::to_string(seed));
    l.seed = static_cast<std::uint64_t>(seed);
  }
  if (auto f = m.get("delay_ticks")) {
    const int d = ctx.integer(*f);
    if (d < 0) ctx.fail(*f, "must be >= 0 ticks, got " + std::to_string(d));
    l.delay_ticks = d;
    const std::int64_t age_limit = age_limit_ticks(p.row_age_limit, p.dt);
    if (l.delay_ticks > age_limit) {
      ctx.fail(*f, "delay of " + std::to_string(d) + " ticks exceeds the age limit of " +
                       std::to_string(age_limit) + " ticks (params.row_age_limit = " +
                       shortest_number(p.row_age_limit) +
                       " s): no row would ever be used; raise row_age_limit");
    }
  }
  return l;
}

std::string stem_of(const std::string& source) {
  std::string s = source;
  if (s.rfind("builtin:", 0) == 0) return s.substr(8);
  return std::filesystem::path(s).stem().string();
}

}  // namespace

Scenario parse_scenario(const std::string& text, const std::string& source,
                        const std::vector<ParamOverride>& overrides) {
  YAML::Node root;
  int second_line = 0;
  try {
    root = YAML::Load(text);
    second_line = second_document_line(text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(source, e.mark.is_null() ? 0 : e.mark.line + 1, "",
                        "YAML syntax error: " + e.msg);
  }
  if (!root || root.IsNull()) {
    throw ScenarioError(source, 1, "",
                        "empty scenario: expected a mapping with name, description, params, "
                        "uavs and targets");
  }
  if (second_line != 0) {
    throw ScenarioError(source, second_line, "",
                        "more than one YAML document; a scenario file holds exactly one");
  }
  if (!root.IsMap()) {
    throw ScenarioError(source, mark_line(root), "",
                        "expected a mapping with name, description, params, uavs and targets; got " +
                            describe(root));
  }

  const Context ctx(source, apply_overrides(root, overrides));
  const MapReader top(ctx, Field{root, "", mark_line(root)}, kTopKeys);

  Scenario s;
  s.source = source;
  s.name = stem_of(source);
  if (auto f = top.get("name")) {
    s.name = ctx.string(*f);
    if (trim(s.name).empty()) ctx.fail(*f, "must not be empty");
  }
  if (auto f = top.get("description")) s.description = ctx.string(*f);

  const ParsedParams pp = parse_params(ctx, top.get("params"));
  validate_params(ctx, pp);
  s.params = pp.params;
  std::vector<UavSource> sources;
  s.uavs = parse_uavs(ctx, top, s.params, sources);
  s.targets = parse_targets(ctx, top);
  if (auto f = top.get("links")) s.links = parse_links(ctx, *f, s.params);
  validate_limits(ctx, pp, sources);
  check_starts_in_limits(ctx, sources);
  if (auto f = top.get("obstacles")) s.obstacles = parse_obstacles(ctx, *f, pp, s.uavs, sources);
  return s;
}

std::vector<std::string> builtin_scenario_names() {
  std::vector<std::string> names;
  for (const auto& b : builtin::builtin_scenarios()) names.emplace_back(b.name);
  return names;
}

std::optional<std::string> builtin_scenario_text(const std::string& name) {
  for (const auto& b : builtin::builtin_scenarios()) {
    if (b.name == name) return std::string(b.text);
  }
  return std::nullopt;
}

void require_wire_limits(const Scenario& scenario) {
  if (scenario.uavs.size() > static_cast<std::size_t>(limits::kMaxUavs)) {
    throw ScenarioError(scenario.source, 0, "uavs",
                        std::to_string(scenario.uavs.size()) + " UAVs: a distributed run carries at most " +
                            std::to_string(limits::kMaxUavs) + " (use swarm run --in-process)");
  }
  if (scenario.targets.size() > static_cast<std::size_t>(limits::kMaxTargets)) {
    throw ScenarioError(scenario.source, 0, "targets",
                        std::to_string(scenario.targets.size()) + " targets: a distributed run carries at most " +
                            std::to_string(limits::kMaxTargets) + " (use swarm run --in-process)");
  }
  if (scenario.name.size() > limits::kMaxName) {
    throw ScenarioError(scenario.source, 0, "name",
                        "a name of " + std::to_string(scenario.name.size()) +
                            " characters: a distributed run carries at most " + std::to_string(limits::kMaxName));
  }
}

namespace {

/// A scenario file is at most limits::kMaxFileBytes (checked before it is read).
void require_file_size(const std::string& file, std::uintmax_t bytes) {
  if (bytes == static_cast<std::uintmax_t>(-1) || bytes <= limits::kMaxFileBytes) return;
  throw ScenarioError(file, 0, "", "the file has " + std::to_string(bytes) +
                                       " bytes: a scenario file has at most " +
                                       std::to_string(limits::kMaxFileBytes));
}

}  // namespace

std::string limits_reference_markdown() {
  using namespace limits;
  const auto n = [](auto v) { return std::to_string(v); };
  std::string md = "| Limit | Value | Applies to | Checked as |\n|---|---|---|---|\n";
  md += "| UAVs | " + n(kMaxUavs) + " | distributed runs | `uavs` |\n";
  md += "| targets | " + n(kMaxTargets) + " | distributed runs | `targets` |\n";
  md += "| scenario name | " + n(kMaxName) + " characters | distributed runs | `name` |\n";
  md += "| scenario text | " + n(kMaxScenarioText) + " bytes | distributed runs (ScenarioInfo) | the file |\n";
  md += "| ticks | " + n(kMaxTicks) + " (round(t_end / dt) + 1) | every run | `params.t_end` |\n";
  md += "| smallest dt | " + general_number(kMinDt) + " s | every run | `params.dt` |\n";
  md += "| scenario file | " + n(kMaxFileBytes) + " bytes | every run | the file |\n";
  return md;
}

Scenario load_scenario(const std::string& path_or_name,
                       const std::vector<ParamOverride>& overrides) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path path(path_or_name);
  if (!path_or_name.empty() && fs::is_regular_file(path, ec)) {
    require_file_size(path_or_name, fs::file_size(path, ec));
    std::ifstream in(path, std::ios::binary);
    if (!in.is_open()) throw ScenarioError(path_or_name, 0, "", "cannot open the file");
    const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    if (in.bad()) throw ScenarioError(path_or_name, 0, "", "cannot read the file");
    return parse_scenario(text, path_or_name, overrides);
  }
  if (!path_or_name.empty() && fs::exists(path, ec)) {
    throw ScenarioError(path_or_name, 0, "", "is not a regular file");
  }

  std::string name = path_or_name;
  if (name.rfind("builtin:", 0) == 0) name = name.substr(8);
  if (name.size() > 5 && name.compare(name.size() - 5, 5, ".yaml") == 0) {
    name.resize(name.size() - 5);
  }
  if (auto text = builtin_scenario_text(name)) {
    return parse_scenario(*text, "builtin:" + name, overrides);
  }

  std::string names;
  for (const auto& n : builtin_scenario_names()) names += (names.empty() ? "" : ", ") + n;
  throw ScenarioError(path_or_name, 0, "",
                      "no such file, and no builtin scenario of that name (builtin scenarios: " +
                          (names.empty() ? std::string("none") : names) + ")");
}

StateVector initial_state(const UavSpec& u) {
  StateVector x;
  x << u.x, u.y, u.theta_deg * std::numbers::pi / 180.0, u.v, u.omega, u.z, u.vz;
  return x;
}

}  // namespace swarm
