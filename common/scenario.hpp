#pragma once
// Scenario: everything one run needs, loaded from YAML (or JSON of the same shape).
// The file format, with the list of checks, is docs/scenarios.md; the `params:` keys are the
// table of common/scenario_params.hpp, and their defaults are those of ScenarioParams below.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "allocator/assignment.hpp"
#include "common/links.hpp"
#include "common/vehicle_state.hpp"
#include "common/repulsion.hpp"  // RepulsionProfile, PsiMode

namespace swarm {


struct TargetMotionSpec {
  enum class Type { kStatic, kConstantVelocity, kCircle };
  Type type = Type::kStatic;
  double vx = 0.0, vy = 0.0;  ///< [m/s] constant_velocity
  double radius = 0.0;        ///< [m] circle radius; (x, y) of the target is the centre
  double omega = 0.0;         ///< [rad/s] circle angular rate (counter-clockwise if > 0)
  double phase_deg = 0.0;     ///< [deg] circle phase at t = 0
};

struct TargetSpec {
  int id = 0;
  double x = 0.0, y = 0.0, z = 0.0;  ///< [m] position at t = 0 (circle: its centre)
  TargetMotionSpec motion;
};

/// A UAV's own `limits:` (MODEL.md §11): the keys of params.limits, each unset unless given.
/// A set key overrides the swarm-wide value of params.limits for this UAV alone.
struct UavLimitSpec {
  std::optional<double> v_min, v_max;  ///< [m/s] planar speed band
  std::optional<double> omega_max;     ///< [rad/s] |ω| bound
  std::optional<double> vz_max;        ///< [m/s] |vz| bound
  std::optional<double> u1_max;        ///< [N] |u1| bound
  std::optional<double> u2_max;        ///< [N m] |u2| bound
  std::optional<double> u3_max;        ///< [m/s^2] |u3| bound
  std::optional<double> governor;      ///< η of the error governor
  /// True when some key is given.
  bool any() const {
    return v_min || v_max || omega_max || vz_max || u1_max || u2_max || u3_max || governor;
  }
};

struct UavSpec {
  int id = 0;
  double x = 0.0, y = 0.0, z = 0.0;  ///< [m] initial body position (z = altitude)
  double theta_deg = 0.0;            ///< [deg] initial heading
  double v = 0.0;                    ///< [m/s] initial planar speed
  double omega = 0.0;                ///< [rad/s] initial yaw rate
  double vz = 0.0;                   ///< [m/s] initial climb rate
  double altitude_cmd = 0.0;         ///< [m] commanded altitude (defaults to params.altitude)
  UavLimitSpec limits;               ///< its own `limits:` (none: params.limits alone)
};

/// A static or moving obstacle (MODEL.md §12). A cylinder stands on the ground: its axis is
/// vertical through (x, y), from z = 0 to z = height. A sphere is centred at (x, y, z).
/// (x, y) moves with `motion` as a target does (circle: (x, y) is the circle's centre).
struct ObstacleSpec {
  enum class Shape { kCylinder, kSphere };
  int id = 0;
  Shape shape = Shape::kCylinder;
  double x = 0.0, y = 0.0, z = 0.0;  ///< [m] at t = 0; z: a sphere's centre altitude
  double radius = 0.0;               ///< [m] > 0
  double height = 0.0;               ///< [m] cylinder height, > 0
  double clearance = 0.0;            ///< [m] >= 0: no body comes closer to the surface
  TargetMotionSpec motion;
};

/// The 7-state vector of `u` at t = 0 (heading converted to radians).
StateVector initial_state(const UavSpec& u);

struct ScenarioParams {
  double m = 1.0, J = 1.0;      ///< [kg], [kg m^2]
  double phi_deg = 85.0;        ///< [deg] sensor depression angle, 0 < φ < 90
  double k1 = 1.0;              ///< [1/s] output error gain, > 0
  double k2 = 1.0;              ///< [1/s] K = -k2 I unless K is given
  std::optional<Eigen::Matrix3d> K;  ///< explicit Hurwitz gain (params.K: 3 rows of 3)
  RepulsionProfile repulsion = RepulsionProfile::kGaussian3d;
  double kappa = 2.0;           ///< [1/s^2] repulsion gain
  double rs = 3.0;              ///< [m] repulsion length scale
  std::array<double, 3> psi{1.0, 1.0, 1.0};  ///< [m] Ψ offset
  PsiMode psi_mode = PsiMode::kPaper;
  double S = 3.0;               ///< [m] altitude-profile neighbour range
  double dt = 0.01;             ///< [s] > 0
  double t_end = 60.0;          ///< [s] > 0; ticks k = 0 .. round(t_end/dt)
  double altitude = 20.0;       ///< [m] default commanded altitude
  double D_l = 40.0, D_w = 40.0;  ///< [m] search area extents (params.D.l, params.D.w)
  double collision_radius = 2.0;  ///< [m]
  double rz_min = 1.0;          ///< [m] altitude floor: at or below it a vehicle faults
  double converge_tol = 1.0;    ///< [m]
  AssignmentMethod assignment = AssignmentMethod::kGreedy;
  // Vehicle-side failsafe for lost controls (MODEL.md §8; sim/failsafe.hpp).
  double failsafe_timeout = 0.5;  ///< [s] T_fs, > 0
  double failsafe_kv = 0.5;       ///< [1/s] speed damping, >= 0
  double failsafe_komega = 2.0;   ///< [1/s] yaw rate damping, >= 0
  double failsafe_kz = 1.0;       ///< [1/s^2] altitude stiffness, >= 0
  double failsafe_dz = 2.0;       ///< [1/s] climb rate damping, >= 0
  /// [s] age rule (MODEL.md §9): another UAV's newest row / pose is used while its age is
  /// at most round(row_age_limit / dt) ticks; older, that UAV is out of the table. >= 0.
  double row_age_limit = 0.1;
  // Vehicle limits (MODEL.md §11; `params.limits.*`): unset = unbounded. Any one set makes
  // the limited controller and the limited plant step active.
  std::optional<double> limit_v_min, limit_v_max;  ///< [m/s] planar speed band
  std::optional<double> limit_omega_max;           ///< [rad/s] |ω| bound
  std::optional<double> limit_vz_max;              ///< [m/s] |vz| bound
  std::optional<double> limit_u1_max;              ///< [N] |u1| bound
  std::optional<double> limit_u2_max;              ///< [N m] |u2| bound
  std::optional<double> limit_u3_max;              ///< [m/s^2] |u3| bound
  std::optional<double> limit_governor;            ///< η of the error governor (0.8 unset)
  // Obstacle avoidance (MODEL.md §12) and the stuck rule (§12.4).
  double obstacle_kappa = 2.0;      ///< [1/s^2] obstacle repulsion gain
  double obstacle_rs = 5.0;         ///< [m] obstacle repulsion length scale
  double obstacle_clearance = 2.0;  ///< [m] clearance of an obstacle that gives none
  double stuck_time = 10.0;         ///< [s] no progress this long: `stuck`
  double stuck_progress = 1.0;      ///< [m] progress: the error falls this much below its best

  /// K as used by the controller: params.K if given, else -k2 I.
  Eigen::Matrix3d gain_matrix() const;
  /// Number of steps: round(t_end / dt).
  std::int64_t num_steps() const;
};

struct Scenario {
  std::string name;
  std::string description;
  std::string source;  ///< file path or "builtin:<name>", for messages
  ScenarioParams params;
  std::vector<UavSpec> uavs;        ///< sorted by increasing id
  std::vector<TargetSpec> targets;  ///< sorted by increasing id
  /// Emulated agent-to-agent links (the `links:` section, MODEL.md §10); absent: ideal links.
  std::optional<LinkParams> links;
  std::vector<ObstacleSpec> obstacles;  ///< the `obstacles:` section, sorted by id
};

/// A scenario error names the file, the line (1-based, 0 if unknown) and the key path
/// (e.g. "params.kappa", "uavs[2].theta_deg"; list indices count in file order, before
/// sorting). what() is "FILE:LINE: KEY: message", or "FILE:LINE: message" when the key is
/// empty (YAML syntax errors, a missing file). An error caused by a --set override has
/// file "--set" and line 0.
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(std::string file, int line, std::string key, const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
};

/// One `--set key=value` override of a parameter by name: "kappa", "repulsion", "D.l",
/// "psi" (value "1,1,1" or "[1,1,1]"), "K" (9 comma-separated numbers, row-major), ...
/// Keys are those of the parameter table (param_override_keys()); an unknown name is a
/// ScenarioError.
struct ParamOverride {
  std::string key;
  std::string value;
};

/// Parses "key=value" (whitespace around key and value is trimmed); throws ScenarioError
/// (file "--set") when there is no '=' or the key is empty.
ParamOverride parse_override(const std::string& assignment);

/// Parses and validates YAML/JSON text. `source` names it in errors. Overrides are applied
/// to the parameters before validation, so a bad override gets the same checks.
/// Throws ScenarioError on any bad input (docs/scenarios.md lists the checks).
/// Without a `name:` key the name is the stem of `source`.
Scenario parse_scenario(const std::string& text, const std::string& source,
                        const std::vector<ParamOverride>& overrides = {});

/// Loads a scenario file, or a builtin scenario by name when `path_or_name` is not an
/// existing file but names one (see builtin_scenario_names()); the name may carry ".yaml"
/// or a "builtin:" prefix, and the Scenario's source is then "builtin:<name>".
/// Throws ScenarioError (a missing file's message lists the builtin names).
Scenario load_scenario(const std::string& path_or_name,
                       const std::vector<ParamOverride>& overrides = {});

/// Throws ScenarioError (key "uavs", "targets" or "name") if the scenario exceeds what the
/// wire carries: common/limits.hpp kMaxUavs, kMaxTargets, kMaxName. Part of
/// every distributed run's checks; the scenario TEXT's size is checked where it is written
/// (middleware::to_scenario_info).
void require_wire_limits(const Scenario& scenario);

/// docs/scenarios.md's "Limits" table, rendered from common/limits.hpp (a markdown table:
/// header, rule, one row per limit). Never throws (except std::bad_alloc).
std::string limits_reference_markdown();

/// Names of the scenarios shipped in scenarios/ and embedded at build time.
std::vector<std::string> builtin_scenario_names();
/// YAML text of a builtin scenario, or std::nullopt.
std::optional<std::string> builtin_scenario_text(const std::string& name);

/// Name of the scenario `swarm run` uses when given none.
inline constexpr const char* kDefaultScenario = "paper_fig5";

std::string_view to_string(RepulsionProfile p);
std::string_view to_string(PsiMode p);

}  // namespace swarm
