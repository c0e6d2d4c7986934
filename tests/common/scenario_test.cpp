// Tests of the scenario loader (common/scenario.hpp) and the shipped scenarios/*.yaml.

#include "common/scenario.hpp"

#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <numbers>
#include <set>
#include <stdexcept>
#include <sstream>
#include <string>
#include <vector>

#include "common/limits.hpp"
#include "common/scenario_params.hpp"
#include "tests/common/scenario_compare.hpp"
#include "tests/support/test_dir.hpp"

namespace swarm {
namespace {

namespace fs = std::filesystem;

// A complete, valid scenario. The line numbers in the table below it are what the error
// tests rely on; the uav and target lists are deliberately not sorted by id.
constexpr const char* kBase = R"(name: test
description: a test scenario
params:
  m: 1.0
  J: 1.0
  phi_deg: 85
  k1: 1
  k2: 1
  repulsion: gaussian3d
  kappa: 2
  rs: 3
  psi: [1, 1, 1]
  psi_mode: paper
  S: 3
  dt: 0.01
  t_end: 10
  altitude: 20
  D: {l: 40, w: 40}
  collision_radius: 2
  rz_min: 1
  converge_tol: 1
  assignment: greedy
uavs:
  - {id: 2, x: 100, y: 100, z: 20, theta_deg: -120, v: 10}
  - {id: 1, x: -100, y: -100, z: 20, theta_deg: 0, v: 10, omega: 0, vz: 0, altitude_cmd: 25}
targets:
  - {id: 1, x: 0, y: 0}
  - {id: 0, x: 5, y: 6, z: 1, motion: {type: circle, radius: 30, omega: 0.05, phase_deg: 90}}
)";
//  1 name            10 kappa          19 collision_radius   28 targets[1] (id 0)
//  2 description     11 rs             20 rz_min
//  3 params          12 psi            21 converge_tol
//  4 m               13 psi_mode       22 assignment
//  5 J               14 S              23 uavs
//  6 phi_deg         15 dt             24 uavs[0] (id 2)
//  7 k1              16 t_end          25 uavs[1] (id 1)
//  8 k2              17 altitude       26 targets
//  9 repulsion       18 D              27 targets[0] (id 1)

constexpr const char* kFile = "x.yaml";

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string join_lines(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

/// kBase with 1-based line `n` replaced by `replacement` (which may hold several lines).
std::string base_with(int n, const std::string& replacement) {
  auto lines = split_lines(kBase);
  lines.at(static_cast<std::size_t>(n - 1)) = replacement;
  return join_lines(lines);
}

/// kBase without 1-based lines first..last.
std::string base_without(int first, int last) {
  auto lines = split_lines(kBase);
  lines.erase(lines.begin() + (first - 1), lines.begin() + last);
  return join_lines(lines);
}

/// `text` with the first occurrence of `from` replaced by `to`.
std::string replace_first(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("replace_first: '" + from + "' not found");
  return text.replace(at, from.size(), to);
}

/// Parses `text` and checks that it throws a ScenarioError with this file, line and key,
/// whose what() holds "FILE:LINE: KEY: " and `fragment`.
::testing::AssertionResult fails_with(const std::string& text, int line, const std::string& key,
                                      const std::string& fragment = "",
                                      const std::vector<ParamOverride>& overrides = {},
                                      const std::string& file = kFile) {
  try {
    const Scenario s = parse_scenario(text, kFile, overrides);
    return ::testing::AssertionFailure() << "no ScenarioError; loaded '" << s.name << "'";
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    std::string prefix = file + ":" + std::to_string(line) + ": ";
    if (!key.empty()) prefix += key + ": ";
    if (e.file() != file || e.line() != line || e.key() != key) {
      return ::testing::AssertionFailure()
             << "got file '" << e.file() << "' line " << e.line() << " key '" << e.key()
             << "', want '" << file << "' " << line << " '" << key << "'; what(): " << what;
    }
    if (what.rfind(prefix, 0) != 0) {
      return ::testing::AssertionFailure() << "what() does not start with '" << prefix
                                           << "': " << what;
    }
    if (what.find(fragment) == std::string::npos) {
      return ::testing::AssertionFailure() << "what() lacks '" << fragment << "': " << what;
    }
    return ::testing::AssertionSuccess() << what;
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "threw a non-ScenarioError: " << e.what();
  }
}

using scenario_testing::expect_same_scenario;

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The running test's own folder (swarm::testing::TestDir, under the build tree), with a
/// helper that writes a file into it.
class TempDir {
 public:
  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  const fs::path& path() const { return dir_.path(); }

 private:
  swarm::testing::TestDir dir_;
};

// ---------------------------------------------------------------------------------------
// Valid input
// ---------------------------------------------------------------------------------------

TEST(ScenarioParse, BaseScenarioLoadsAllFields) {
  const Scenario s = parse_scenario(kBase, kFile);
  EXPECT_EQ(s.name, "test");
  EXPECT_EQ(s.description, "a test scenario");
  EXPECT_EQ(s.source, kFile);
  EXPECT_EQ(s.params.phi_deg, 85.0);
  EXPECT_EQ(s.params.repulsion, RepulsionProfile::kGaussian3d);
  EXPECT_EQ(s.params.t_end, 10.0);
  EXPECT_EQ(s.params.num_steps(), 1000);
  EXPECT_FALSE(s.params.K.has_value());

  ASSERT_EQ(s.uavs.size(), 2u);
  EXPECT_EQ(s.uavs[0].id, 1);  // sorted by id
  EXPECT_EQ(s.uavs[0].x, -100.0);
  EXPECT_EQ(s.uavs[0].altitude_cmd, 25.0);
  EXPECT_EQ(s.uavs[1].id, 2);
  EXPECT_EQ(s.uavs[1].theta_deg, -120.0);
  EXPECT_EQ(s.uavs[1].v, 10.0);
  EXPECT_EQ(s.uavs[1].omega, 0.0);
  EXPECT_EQ(s.uavs[1].vz, 0.0);
  EXPECT_EQ(s.uavs[1].altitude_cmd, 20.0);  // defaults to params.altitude

  ASSERT_EQ(s.targets.size(), 2u);
  EXPECT_EQ(s.targets[0].id, 0);  // sorted by id
  EXPECT_EQ(s.targets[0].x, 5.0);
  EXPECT_EQ(s.targets[0].y, 6.0);
  EXPECT_EQ(s.targets[0].z, 1.0);
  EXPECT_EQ(s.targets[0].motion.type, TargetMotionSpec::Type::kCircle);
  EXPECT_EQ(s.targets[0].motion.radius, 30.0);
  EXPECT_EQ(s.targets[0].motion.omega, 0.05);
  EXPECT_EQ(s.targets[0].motion.phase_deg, 90.0);
  EXPECT_EQ(s.targets[1].id, 1);
  EXPECT_EQ(s.targets[1].z, 0.0);  // default
  EXPECT_EQ(s.targets[1].motion.type, TargetMotionSpec::Type::kStatic);  // default
}

TEST(ScenarioParse, DefaultsComeFromTheHeader) {
  const Scenario s = parse_scenario(
      "uavs: [{id: 7, x: 1, y: 2, z: 30}]\ntargets: [{id: 3, x: 4, y: 5}]\n",
      "some/dir/minimal.yaml");
  EXPECT_EQ(s.name, "minimal");  // no name: the file's stem
  EXPECT_EQ(s.description, "");
  const ScenarioParams d;
  const ScenarioParams& p = s.params;
  EXPECT_EQ(p.m, d.m);
  EXPECT_EQ(p.J, d.J);
  EXPECT_EQ(p.phi_deg, 85.0);
  EXPECT_EQ(p.k1, 1.0);
  EXPECT_EQ(p.k2, 1.0);
  EXPECT_FALSE(p.K.has_value());
  EXPECT_EQ(p.repulsion, RepulsionProfile::kGaussian3d);
  EXPECT_EQ(p.kappa, 2.0);
  EXPECT_EQ(p.rs, 3.0);
  EXPECT_EQ(p.psi, (std::array<double, 3>{1.0, 1.0, 1.0}));
  EXPECT_EQ(p.psi_mode, PsiMode::kPaper);
  EXPECT_EQ(p.S, 3.0);
  EXPECT_EQ(p.dt, 0.01);
  EXPECT_EQ(p.t_end, 60.0);
  EXPECT_EQ(p.num_steps(), 6000);
  EXPECT_EQ(p.altitude, 20.0);
  EXPECT_EQ(p.D_l, 40.0);
  EXPECT_EQ(p.D_w, 40.0);
  EXPECT_EQ(p.collision_radius, 2.0);
  EXPECT_EQ(p.rz_min, 1.0);
  EXPECT_EQ(p.converge_tol, 1.0);
  EXPECT_EQ(p.assignment, AssignmentMethod::kGreedy);
  EXPECT_EQ(p.gain_matrix(), -Eigen::Matrix3d::Identity());
  for (const ParamDescriptor& row : scenario_param_table()) {  // every row, new ones too
    EXPECT_EQ(param_value_yaml(row, p), param_value_yaml(row, d)) << row.key;
  }

  ASSERT_EQ(s.uavs.size(), 1u);
  const UavSpec& u = s.uavs[0];
  EXPECT_EQ(u.id, 7);
  EXPECT_EQ(u.z, 30.0);
  EXPECT_EQ(u.theta_deg, 0.0);
  EXPECT_EQ(u.v, 0.0);
  EXPECT_EQ(u.omega, 0.0);
  EXPECT_EQ(u.vz, 0.0);
  EXPECT_EQ(u.altitude_cmd, 20.0);
  ASSERT_EQ(s.targets.size(), 1u);
  EXPECT_EQ(s.targets[0].z, 0.0);
  EXPECT_EQ(s.targets[0].motion.type, TargetMotionSpec::Type::kStatic);
}

TEST(ScenarioParse, EmptyParamsAndPartialDKeepDefaults) {
  const Scenario a = parse_scenario(base_without(4, 22), kFile);
  EXPECT_EQ(a.params.kappa, 2.0);
  EXPECT_EQ(a.params.t_end, 60.0);
  EXPECT_EQ(a.params.D_l, 40.0);
  const Scenario b = parse_scenario(base_without(3, 22), kFile);  // no params at all
  EXPECT_EQ(b.params.phi_deg, 85.0);
  const Scenario c = parse_scenario(base_with(18, "  D: {w: 70}"), kFile);
  EXPECT_EQ(c.params.D_l, 40.0);
  EXPECT_EQ(c.params.D_w, 70.0);
}

TEST(ScenarioParse, SortsUavsAndTargetsById) {
  const Scenario s = parse_scenario(R"(uavs:
  - {id: 5, x: 5, y: 0, z: 20}
  - {id: 3, x: 3, y: 0, z: 20}
  - {id: 9, x: 9, y: 0, z: 20}
  - {id: -1, x: -1, y: 0, z: 20}
targets:
  - {id: 20, x: 20, y: 0}
  - {id: 10, x: 10, y: 0}
  - {id: 30, x: 30, y: 0}
)",
                                    kFile);
  std::vector<int> ids;
  for (const auto& u : s.uavs) {
    ids.push_back(u.id);
    EXPECT_EQ(u.x, u.id);  // the fields travel with their id
  }
  EXPECT_EQ(ids, (std::vector<int>{-1, 3, 5, 9}));
  ids.clear();
  for (const auto& t : s.targets) {
    ids.push_back(t.id);
    EXPECT_EQ(t.x, t.id);
  }
  EXPECT_EQ(ids, (std::vector<int>{10, 20, 30}));
}

TEST(ScenarioParse, TargetMotionTypes) {
  const Scenario s = parse_scenario(R"(uavs: [{id: 1, x: 0, y: 0, z: 20}]
targets:
  - {id: 1, x: 1, y: 2, z: 3, motion: {type: static}}
  - {id: 2, x: 0, y: 0, motion: {type: constant_velocity, vx: 1.5, vy: -0.5}}
  - {id: 3, x: 0, y: 0, motion: {type: constant_velocity, vx: 2}}
  - {id: 4, x: 0, y: 0, motion: {type: circle, radius: 30, omega: -0.05}}
  - {id: 5, x: 0, y: 0, motion: {type: circle, radius: 0, omega: 1, phase_deg: 45}}
)",
                                    kFile);
  ASSERT_EQ(s.targets.size(), 5u);
  EXPECT_EQ(s.targets[0].motion.type, TargetMotionSpec::Type::kStatic);
  EXPECT_EQ(s.targets[0].z, 3.0);
  EXPECT_EQ(s.targets[1].motion.type, TargetMotionSpec::Type::kConstantVelocity);
  EXPECT_EQ(s.targets[1].motion.vx, 1.5);
  EXPECT_EQ(s.targets[1].motion.vy, -0.5);
  EXPECT_EQ(s.targets[2].motion.vx, 2.0);
  EXPECT_EQ(s.targets[2].motion.vy, 0.0);
  EXPECT_EQ(s.targets[3].motion.type, TargetMotionSpec::Type::kCircle);
  EXPECT_EQ(s.targets[3].motion.radius, 30.0);
  EXPECT_EQ(s.targets[3].motion.omega, -0.05);
  EXPECT_EQ(s.targets[3].motion.phase_deg, 0.0);
  EXPECT_EQ(s.targets[4].motion.radius, 0.0);
  EXPECT_EQ(s.targets[4].motion.phase_deg, 45.0);
}

TEST(ScenarioParse, EnumerationsAndExplicitGainMatrix) {
  Scenario s = parse_scenario(base_with(9, "  repulsion: none"), kFile);
  EXPECT_EQ(s.params.repulsion, RepulsionProfile::kNone);
  s = parse_scenario(base_with(9, "  repulsion: altitude"), kFile);
  EXPECT_EQ(s.params.repulsion, RepulsionProfile::kAltitude);
  s = parse_scenario(base_with(13, "  psi_mode: antisymmetric"), kFile);
  EXPECT_EQ(s.params.psi_mode, PsiMode::kAntisymmetric);
  s = parse_scenario(base_with(22, "  assignment: optimal"), kFile);
  EXPECT_EQ(s.params.assignment, AssignmentMethod::kOptimal);

  // A non-symmetric Hurwitz K (eigenvalues -1, -1, -2) and one with complex eigenvalues.
  s = parse_scenario(base_with(8, "  K: [[-1, 5, 0], [0, -1, 0], [0, 0, -2]]"), kFile);
  ASSERT_TRUE(s.params.K.has_value());
  Eigen::Matrix3d K;
  K << -1, 5, 0, 0, -1, 0, 0, 0, -2;
  EXPECT_EQ(s.params.gain_matrix(), K);
  s = parse_scenario(base_with(8, "  K:\n    - [-1, -2, 0]\n    - [2, -1, 0]\n    - [0, 0, -3]"),
                     kFile);
  ASSERT_TRUE(s.params.K.has_value());
  EXPECT_EQ((*s.params.K)(1, 0), 2.0);

  s = parse_scenario(base_with(8, "  k2: 2.5"), kFile);
  EXPECT_EQ(s.params.gain_matrix(), -2.5 * Eigen::Matrix3d::Identity());
}

TEST(ScenarioParse, NumberSpellings) {
  Scenario s = parse_scenario(base_with(10, "  kappa: 0"), kFile);  // kappa = 0 is allowed
  EXPECT_EQ(s.params.kappa, 0.0);
  s = parse_scenario(base_with(10, "  kappa: 2.5e-1"), kFile);
  EXPECT_EQ(s.params.kappa, 0.25);
  s = parse_scenario(base_with(10, "  kappa: +.5"), kFile);
  EXPECT_EQ(s.params.kappa, 0.5);
  s = parse_scenario(base_with(14, "  S: 0"), kFile);
  EXPECT_EQ(s.params.S, 0.0);
  s = parse_scenario(base_with(19, "  collision_radius: 0"), kFile);
  EXPECT_EQ(s.params.collision_radius, 0.0);
  s = parse_scenario(base_with(20, "  rz_min: 0"), kFile);
  EXPECT_EQ(s.params.rz_min, 0.0);
  // t_end / dt within 1e-9 of a whole number: 0.1 / 0.01 = 10.000000000000002.
  s = parse_scenario(base_with(16, "  t_end: 0.1"), kFile);
  EXPECT_EQ(s.params.num_steps(), 10);
  s = parse_scenario(base_with(16, "  t_end: 0.7") , kFile);
  EXPECT_EQ(s.params.num_steps(), 70);
}

TEST(ScenarioParse, JsonOfTheSameShapeEqualsYaml) {
  constexpr const char* kYaml = R"(name: same
description: one scenario, two spellings
params:
  phi_deg: 80
  K: [[-2, 0, 0], [0, -2, 0], [0, 0, -3]]
  repulsion: altitude
  psi: [1, -2, 0.5]
  psi_mode: antisymmetric
  dt: 0.02
  t_end: 12
  D: {l: 90, w: 50}
  assignment: optimal
uavs:
  - {id: 3, x: 1.5, y: -2, z: 18, theta_deg: 45, v: 8, omega: 0.1, vz: -0.2, altitude_cmd: 15}
  - {id: 1, x: 0, y: 0, z: 20}
targets:
  - {id: 2, x: 10, y: 0, motion: {type: constant_velocity, vx: 1, vy: 2}}
  - {id: 1, x: -10, y: 0, z: 0, motion: {type: circle, radius: 5, omega: 0.2, phase_deg: 30}}
)";
  constexpr const char* kJson = R"({
  "name": "same",
  "description": "one scenario, two spellings",
  "params": {
    "phi_deg": 80,
    "K": [[-2, 0, 0], [0, -2, 0], [0, 0, -3]],
    "repulsion": "altitude",
    "psi": [1, -2, 0.5],
    "psi_mode": "antisymmetric",
    "dt": 0.02,
    "t_end": 12,
    "D": {"l": 90, "w": 50},
    "assignment": "optimal"
  },
  "uavs": [
    {"id": 3, "x": 1.5, "y": -2, "z": 18, "theta_deg": 45, "v": 8, "omega": 0.1,
     "vz": -0.2, "altitude_cmd": 15},
    {"id": 1, "x": 0, "y": 0, "z": 20}
  ],
  "targets": [
    {"id": 2, "x": 10, "y": 0, "motion": {"type": "constant_velocity", "vx": 1, "vy": 2}},
    {"id": 1, "x": -10, "y": 0, "z": 0,
     "motion": {"type": "circle", "radius": 5, "omega": 0.2, "phase_deg": 30}}
  ]
}
)";
  const Scenario y = parse_scenario(kYaml, "same.yaml");
  const Scenario j = parse_scenario(kJson, "same.json");
  expect_same_scenario(y, j);
  EXPECT_EQ(j.params.repulsion, RepulsionProfile::kAltitude);
  EXPECT_EQ(j.params.psi, (std::array<double, 3>{1.0, -2.0, 0.5}));
  EXPECT_EQ(j.uavs.front().id, 1);
  EXPECT_EQ(j.targets.front().motion.type, TargetMotionSpec::Type::kCircle);

  // A JSON file through load_scenario, and JSON errors carry lines too.
  TempDir tmp;
  const fs::path p = tmp.write("same.json", kJson);
  expect_same_scenario(load_scenario(p.string()), y);
  std::string bad = kJson;
  bad = replace_first(bad, "\"dt\": 0.02", "\"dt\": \"0.02\"");  // a string, on line 10
  EXPECT_TRUE(fails_with(bad, 10, "params.dt", "expected a number, got the string \"0.02\""));
}

// ---------------------------------------------------------------------------------------
// Builtin scenarios
// ---------------------------------------------------------------------------------------

void expect_common_builtin_values(const Scenario& s) {
  SCOPED_TRACE(s.name);
  const ScenarioParams& p = s.params;
  EXPECT_EQ(p.m, 1.0);
  EXPECT_EQ(p.J, 1.0);
  EXPECT_EQ(p.k1, 1.0);
  EXPECT_EQ(p.k2, 1.0);
  EXPECT_FALSE(p.K.has_value());
  EXPECT_EQ(p.phi_deg, 85.0);
  EXPECT_EQ(p.dt, 0.01);
  if (s.name == "swarm_24x4") {
    // The swarm needs stronger, wider repulsion to keep 20 UAVs at the centroid apart.
    EXPECT_EQ(p.kappa, 5.0);
    EXPECT_EQ(p.rs, 6.0);
  } else {
    EXPECT_EQ(p.kappa, 2.0);
    EXPECT_EQ(p.rs, 3.0);
  }
  EXPECT_EQ(p.psi, (std::array<double, 3>{1.0, 1.0, 1.0}));
  EXPECT_EQ(p.S, 3.0);
  EXPECT_EQ(p.altitude, 20.0);
  EXPECT_EQ(p.collision_radius, 2.0);
  EXPECT_EQ(p.rz_min, 1.0);
  EXPECT_EQ(p.converge_tol, 1.0);
  EXPECT_FALSE(s.description.empty());
  for (const UavSpec& u : s.uavs) {
    EXPECT_EQ(u.z, 20.0) << "uav " << u.id;
    EXPECT_EQ(u.altitude_cmd, 20.0) << "uav " << u.id;
    EXPECT_EQ(u.v, 10.0) << "uav " << u.id;
    EXPECT_EQ(u.omega, 0.0) << "uav " << u.id;
    EXPECT_EQ(u.vz, 0.0) << "uav " << u.id;
  }
  EXPECT_TRUE(std::is_sorted(s.uavs.begin(), s.uavs.end(),
                             [](const auto& a, const auto& b) { return a.id < b.id; }));
  EXPECT_TRUE(std::is_sorted(s.targets.begin(), s.targets.end(),
                             [](const auto& a, const auto& b) { return a.id < b.id; }));
}

/// Whether the footprint-free body position (x, y) is outside D around the targets'
/// centroid at t = 0 (a margin covers the footprint offset L = cot φ · z).
bool starts_outside_area(const Scenario& s, const UavSpec& u) {
  double cx = 0.0, cy = 0.0;
  for (const auto& t : s.targets) {
    double x = t.x, y = t.y;
    if (t.motion.type == TargetMotionSpec::Type::kCircle) {
      const double ph = t.motion.phase_deg * std::numbers::pi / 180.0;
      x += t.motion.radius * std::cos(ph);
      y += t.motion.radius * std::sin(ph);
    }
    cx += x;
    cy += y;
  }
  cx /= static_cast<double>(s.targets.size());
  cy /= static_cast<double>(s.targets.size());
  const double margin = u.z / std::tan(s.params.phi_deg * std::numbers::pi / 180.0) + 1.0;
  return std::abs(u.x - cx) > s.params.D_l / 2 + margin ||
         std::abs(u.y - cy) > s.params.D_w / 2 + margin;
}

TEST(BuiltinScenarios, NamesAreTheShippedFiles) {
  const std::vector<std::string> names = builtin_scenario_names();
  const std::set<std::string> expected = {
      "far_targets", "local_minimum", "mixed_limits", "moving_targets", "obstacles_moving",
      "obstacles_static", "paper_fig2", "paper_fig3", "paper_fig4", "paper_fig5",
      "range_split", "swarm_24x4"};
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()), expected);
  EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
  EXPECT_NE(std::find(names.begin(), names.end(), kDefaultScenario), names.end());
  EXPECT_FALSE(builtin_scenario_text("no_such_scenario").has_value());
}

TEST(BuiltinScenarios, EmbeddedTextEqualsTheFilesOnDisk) {
  const fs::path dir = SWARM_SCENARIO_DIR;
  std::set<std::string> on_disk;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ".yaml") on_disk.insert(entry.path().stem().string());
  }
  const auto names = builtin_scenario_names();
  EXPECT_EQ(on_disk, std::set<std::string>(names.begin(), names.end()));
  for (const auto& name : names) {
    const auto text = builtin_scenario_text(name);
    ASSERT_TRUE(text.has_value()) << name;
    EXPECT_EQ(*text, read_file(dir / (name + ".yaml"))) << name;
    // Loading the file by path and the builtin by name gives the same scenario.
    const Scenario from_file = load_scenario((dir / (name + ".yaml")).string());
    const Scenario builtin = load_scenario(name);
    EXPECT_EQ(from_file.source, (dir / (name + ".yaml")).string());
    EXPECT_EQ(builtin.source, "builtin:" + name);
    EXPECT_EQ(builtin.name, name);  // each file's name: matches its file name
    expect_same_scenario(from_file, builtin);
  }
}

TEST(BuiltinScenarios, EveryBuiltinLoadsWithTheCommonValues) {
  for (const auto& name : builtin_scenario_names()) {
    SCOPED_TRACE(name);
    const Scenario s = load_scenario(name);
    expect_common_builtin_values(s);
    // Every UAV pair starts at least 10 m apart.
    for (std::size_t i = 0; i < s.uavs.size(); ++i) {
      for (std::size_t j = i + 1; j < s.uavs.size(); ++j) {
        const double d = std::hypot(s.uavs[i].x - s.uavs[j].x, s.uavs[i].y - s.uavs[j].y);
        EXPECT_GE(d, 10.0) << s.uavs[i].id << " " << s.uavs[j].id;
      }
    }
  }
}

TEST(BuiltinScenarios, PaperFigures2To4) {
  struct Case {
    const char* name;
    RepulsionProfile repulsion;
    double t_end;
  };
  for (const Case c : {Case{"paper_fig2", RepulsionProfile::kNone, 30.0},
                       Case{"paper_fig3", RepulsionProfile::kGaussian3d, 60.0},
                       Case{"paper_fig4", RepulsionProfile::kAltitude, 60.0}}) {
    SCOPED_TRACE(c.name);
    const Scenario s = load_scenario(c.name);
    EXPECT_EQ(s.name, c.name);
    EXPECT_EQ(s.params.repulsion, c.repulsion);
    EXPECT_EQ(s.params.t_end, c.t_end);
    EXPECT_EQ(s.params.num_steps(), static_cast<std::int64_t>(c.t_end * 100));
    EXPECT_EQ(s.params.psi_mode, PsiMode::kPaper);
    EXPECT_EQ(s.params.D_l, 40.0);
    EXPECT_EQ(s.params.D_w, 40.0);
    ASSERT_EQ(s.targets.size(), 1u);
    EXPECT_EQ(s.targets[0].id, 1);
    EXPECT_EQ(s.targets[0].x, 0.0);
    EXPECT_EQ(s.targets[0].y, 0.0);
    EXPECT_EQ(s.targets[0].z, 0.0);
    EXPECT_EQ(s.targets[0].motion.type, TargetMotionSpec::Type::kStatic);
    ASSERT_EQ(s.uavs.size(), 3u);
    const double want[3][3] = {{-100, -100, 0}, {100, 100, -120}, {0, 100, -60}};
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(s.uavs[i].id, i + 1);
      EXPECT_EQ(s.uavs[i].x, want[i][0]);
      EXPECT_EQ(s.uavs[i].y, want[i][1]);
      EXPECT_EQ(s.uavs[i].theta_deg, want[i][2]);
    }
  }
}

TEST(BuiltinScenarios, PaperFigure5) {
  const Scenario s = load_scenario("paper_fig5");
  EXPECT_EQ(s.params.repulsion, RepulsionProfile::kGaussian3d);
  EXPECT_EQ(s.params.psi_mode, PsiMode::kPaper);
  EXPECT_EQ(s.params.D_l, 120.0);
  EXPECT_EQ(s.params.D_w, 60.0);
  EXPECT_EQ(s.params.t_end, 80.0);
  ASSERT_EQ(s.targets.size(), 2u);
  EXPECT_EQ(s.targets[0].id, 1);
  EXPECT_EQ(s.targets[0].x, 40.0);
  EXPECT_EQ(s.targets[0].y, 0.0);
  EXPECT_EQ(s.targets[1].id, 2);
  EXPECT_EQ(s.targets[1].x, -40.0);
  EXPECT_EQ(s.targets[1].y, 0.0);
  for (const auto& t : s.targets) EXPECT_EQ(t.motion.type, TargetMotionSpec::Type::kStatic);
  ASSERT_EQ(s.uavs.size(), 3u);
  const double want[3][3] = {{-100, -100, 30}, {100, 100, -150}, {-10, 160, -80}};
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(s.uavs[i].id, i + 1);
    EXPECT_EQ(s.uavs[i].x, want[i][0]);
    EXPECT_EQ(s.uavs[i].y, want[i][1]);
    EXPECT_EQ(s.uavs[i].theta_deg, want[i][2]);
  }
}

TEST(BuiltinScenarios, MovingTargets) {
  const Scenario s = load_scenario("moving_targets");
  EXPECT_EQ(s.params.repulsion, RepulsionProfile::kGaussian3d);
  EXPECT_EQ(s.params.t_end, 120.0);
  EXPECT_GE(s.params.D_l, 160.0);
  EXPECT_GE(s.params.D_w, 160.0);
  EXPECT_GE(s.uavs.size(), 3u);
  EXPECT_LE(s.uavs.size(), 4u);
  ASSERT_EQ(s.targets.size(), 2u);
  EXPECT_EQ(s.targets[0].motion.type, TargetMotionSpec::Type::kConstantVelocity);
  EXPECT_EQ(s.targets[0].motion.vx, 1.5);
  EXPECT_EQ(s.targets[1].motion.type, TargetMotionSpec::Type::kCircle);
  EXPECT_EQ(s.targets[1].motion.radius, 30.0);
  EXPECT_EQ(s.targets[1].motion.omega, 0.05);
  for (const auto& u : s.uavs) EXPECT_TRUE(starts_outside_area(s, u)) << "uav " << u.id;
}

TEST(BuiltinScenarios, Swarm24x4) {
  const Scenario s = load_scenario("swarm_24x4");
  EXPECT_EQ(s.params.repulsion, RepulsionProfile::kGaussian3d);
  EXPECT_EQ(s.params.psi_mode, PsiMode::kAntisymmetric);
  EXPECT_EQ(s.params.D_l, 200.0);
  EXPECT_EQ(s.params.D_w, 200.0);
  EXPECT_EQ(s.params.t_end, 60.0);
  ASSERT_EQ(s.uavs.size(), 24u);
  for (int i = 0; i < 24; ++i) EXPECT_EQ(s.uavs[static_cast<std::size_t>(i)].id, i + 1);
  ASSERT_EQ(s.targets.size(), 4u);
  for (const auto& t : s.targets) {
    EXPECT_EQ(std::abs(t.x), 50.0);
    EXPECT_EQ(std::abs(t.y), 50.0);
    EXPECT_EQ(t.motion.type, TargetMotionSpec::Type::kStatic);
  }
  for (const auto& u : s.uavs) {
    EXPECT_TRUE(starts_outside_area(s, u)) << "uav " << u.id;
    // Heading roughly toward the centre: within 30 degrees of the bearing to (0, 0).
    const double bearing = std::atan2(-u.y, -u.x);
    const double heading = u.theta_deg * std::numbers::pi / 180.0;
    const double diff = std::remainder(heading - bearing, 2 * std::numbers::pi);
    EXPECT_LT(std::abs(diff), std::numbers::pi / 6) << "uav " << u.id;
  }
}

// ---------------------------------------------------------------------------------------
// load_scenario
// ---------------------------------------------------------------------------------------

TEST(LoadScenario, BuiltinByNameWithOrWithoutExtension) {
  EXPECT_EQ(load_scenario("paper_fig5").source, "builtin:paper_fig5");
  EXPECT_EQ(load_scenario("paper_fig5.yaml").source, "builtin:paper_fig5");
  EXPECT_EQ(load_scenario("builtin:paper_fig5").source, "builtin:paper_fig5");
  EXPECT_EQ(load_scenario(kDefaultScenario).name, kDefaultScenario);
}

TEST(LoadScenario, AnExistingFileWinsOverTheBuiltinName) {
  TempDir tmp;
  const fs::path p = tmp.write("paper_fig5.yaml", kBase);
  const fs::path old = fs::current_path();
  fs::current_path(tmp.path());
  const Scenario s = load_scenario("paper_fig5.yaml");
  fs::current_path(old);
  EXPECT_EQ(s.name, "test");
  EXPECT_EQ(s.source, "paper_fig5.yaml");
}

TEST(LoadScenario, MissingFileListsBuiltins) {
  try {
    load_scenario("no/such/file.yaml");
    FAIL() << "no ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), "no/such/file.yaml");
    EXPECT_EQ(e.line(), 0);
    const std::string what = e.what();
    EXPECT_NE(what.find("no/such/file.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find("no such file"), std::string::npos) << what;
    for (const auto& name : builtin_scenario_names()) {
      EXPECT_NE(what.find(name), std::string::npos) << name << " not listed: " << what;
    }
  }
}

TEST(LoadScenario, DirectoryIsNotAScenario) {
  TempDir tmp;
  try {
    load_scenario(tmp.path().string());
    FAIL() << "no ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), tmp.path().string());
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos);
  }
}

TEST(LoadScenario, ErrorsInAFileNameTheFileAndLine) {
  TempDir tmp;
  const fs::path p = tmp.write("bad.yaml", base_with(15, "  dt: 0"));
  try {
    load_scenario(p.string());
    FAIL() << "no ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()), p.string() + ":15: params.dt: must be > 0 s, got 0");
  }
}

TEST(LoadScenario, BuiltinWithOverrides) {
  const Scenario s = load_scenario("paper_fig3", {{"repulsion", "altitude"}, {"t_end", "5"}});
  EXPECT_EQ(s.params.repulsion, RepulsionProfile::kAltitude);
  EXPECT_EQ(s.params.num_steps(), 500);
  try {
    load_scenario("paper_fig3", {{"kappa", "-1"}});
    FAIL() << "no ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), "--set");
    EXPECT_EQ(e.key(), "params.kappa");
    EXPECT_NE(std::string(e.what()).find("builtin:paper_fig3"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------------------
// Bad input: one test per kind of error
// ---------------------------------------------------------------------------------------

TEST(ScenarioErrors, MessageFormat) {
  const ScenarioError e("scenarios/x.yaml", 12, "params.phi_deg", "must lie in (0, 90) degrees, got 95");
  EXPECT_STREQ(e.what(), "scenarios/x.yaml:12: params.phi_deg: must lie in (0, 90) degrees, got 95");
  EXPECT_EQ(e.file(), "scenarios/x.yaml");
  EXPECT_EQ(e.line(), 12);
  EXPECT_EQ(e.key(), "params.phi_deg");
  const ScenarioError file_level("x.yaml", 3, "", "YAML syntax error: bad");
  EXPECT_STREQ(file_level.what(), "x.yaml:3: YAML syntax error: bad");  // no key, no ": : "
}

TEST(ScenarioErrors, UnknownKeysAtEveryLevel) {
  EXPECT_TRUE(fails_with(base_with(2, "descripton: typo"), 2, "descripton",
                         "unknown key 'descripton' (did you mean 'description'?)"));
  EXPECT_TRUE(fails_with(base_with(10, "  kapa: 2"), 10, "params.kapa", "did you mean 'kappa'"));
  EXPECT_TRUE(fails_with(base_with(18, "  D: {l: 40, h: 40}"), 18, "params.D.h", "unknown key 'h'"));
  EXPECT_TRUE(fails_with(base_with(24, "  - {id: 2, x: 1, y: 1, z: 20, heading: 3}"), 24,
                         "uavs[0].heading", "unknown key 'heading'"));
  EXPECT_TRUE(fails_with(base_with(27, "  - {id: 1, x: 0, y: 0, vx: 1}"), 27, "targets[0].vx",
                         "unknown key 'vx'"));
  EXPECT_TRUE(fails_with(base_with(27, "  - {id: 1, x: 0, y: 0, motion: {type: static, speed: 1}}"),
                         27, "targets[0].motion.speed", "unknown key 'speed'"));
}

TEST(ScenarioErrors, DuplicateYamlKey) {
  EXPECT_TRUE(fails_with(base_with(11, "  kappa: 3"), 11, "params.kappa",
                         "duplicate key 'kappa' (first given on line 10)"));
}

TEST(ScenarioErrors, MotionFieldsOfAnotherType) {
  EXPECT_TRUE(fails_with(base_with(27, "  - {id: 1, x: 0, y: 0, motion: {type: static, radius: 3}}"),
                         27, "targets[0].motion.radius", "does not apply to motion type static"));
  EXPECT_TRUE(fails_with(
      base_with(27, "  - {id: 1, x: 0, y: 0, motion: {type: constant_velocity, omega: 3}}"), 27,
      "targets[0].motion.omega", "does not apply to motion type constant_velocity"));
  EXPECT_TRUE(fails_with(
      base_with(27, "  - {id: 1, x: 0, y: 0, motion: {type: circle, radius: 3, omega: 1, vx: 1}}"),
      27, "targets[0].motion.vx", "does not apply to motion type circle"));
}

TEST(ScenarioErrors, MissingFields) {
  EXPECT_TRUE(fails_with(base_with(24, "  - {id: 2, x: 100, y: 100}"), 24, "uavs[0].z",
                         "missing required key 'z'"));
  EXPECT_TRUE(fails_with(base_with(25, "  - {x: 1, y: 1, z: 20}"), 25, "uavs[1].id",
                         "missing required key 'id'"));
  EXPECT_TRUE(fails_with(base_with(27, "  - {id: 1, x: 0}"), 27, "targets[0].y",
                         "missing required key 'y'"));
  EXPECT_TRUE(fails_with(base_with(27, "  - {id: 1, x: 0, y: 0, motion: {radius: 3}}"), 27,
                         "targets[0].motion.type", "missing required key 'type'"));
  EXPECT_TRUE(fails_with(base_with(28, "  - {id: 0, x: 5, y: 6, motion: {type: circle, omega: 1}}"),
                         28, "targets[1].motion.radius", "missing required key 'radius'"));
  EXPECT_TRUE(fails_with(base_without(23, 25), 1, "uavs", "missing required key 'uavs'"));
  EXPECT_TRUE(fails_with(base_without(26, 28), 1, "targets", "missing required key 'targets'"));
}

TEST(ScenarioErrors, MistypedFields) {
  EXPECT_TRUE(fails_with(base_with(10, "  kappa: abc"), 10, "params.kappa",
                         "expected a number, got 'abc'"));
  EXPECT_TRUE(fails_with(base_with(10, "  kappa: \"2\""), 10, "params.kappa",
                         "expected a number, got the string \"2\""));
  EXPECT_TRUE(fails_with(base_with(10, "  kappa: [2]"), 10, "params.kappa",
                         "expected a number, got a sequence"));
  EXPECT_TRUE(fails_with(base_with(10, "  kappa: true"), 10, "params.kappa", "expected a number"));
  EXPECT_TRUE(fails_with(base_with(10, "  kappa:"), 10, "params.kappa",
                         "expected a number, got nothing"));
  EXPECT_TRUE(fails_with(base_with(25, "  - {id: 1, x: -100, y: -100, z: 20, theta_deg: north}"), 25,
                         "uavs[1].theta_deg", "expected a number, got 'north'"));
  EXPECT_TRUE(fails_with(base_with(28, "  - {id: 0, x: 5, y: 6, z: 1, motion: static}"), 28,
                         "targets[1].motion", "expected a mapping"));
  EXPECT_TRUE(fails_with(base_with(9, "  repulsion: gauss"), 9, "params.repulsion",
                         "must be one of none, gaussian3d, altitude; got 'gauss'"));
  EXPECT_TRUE(fails_with(base_with(13, "  psi_mode: symmetric"), 13, "params.psi_mode",
                         "must be one of paper, antisymmetric"));
  EXPECT_TRUE(fails_with(base_with(22, "  assignment: best"), 22, "params.assignment",
                         "must be one of greedy, optimal"));
  EXPECT_TRUE(fails_with(base_with(28, "  - {id: 0, x: 5, y: 6, motion: {type: spiral}}"), 28,
                         "targets[1].motion.type", "must be one of static, constant_velocity, circle"));
  EXPECT_TRUE(fails_with(base_with(12, "  psi: [1, 1]"), 12, "params.psi",
                         "expected 3 numbers [x, y, z], got 2 items"));
  EXPECT_TRUE(fails_with(base_with(12, "  psi: [1, x, 1]"), 12, "params.psi[1]",
                         "expected a number"));
  EXPECT_TRUE(fails_with(base_with(8, "  K: [[-1, 0, 0], [0, -1, 0]]"), 8, "params.K",
                         "expected 3 rows of 3 numbers"));
  EXPECT_TRUE(fails_with(base_with(8, "  K: [[-1, 0, 0], [0, -1], [0, 0, -1]]"), 8, "params.K[1]",
                         "expected a row of 3 numbers, got 2 items"));
  EXPECT_TRUE(fails_with(base_with(18, "  D: 40"), 18, "params.D", "expected a mapping"));
  EXPECT_TRUE(fails_with(replace_first(base_without(4, 22), "params:", "params: [1, 2]"), 3,
                         "params", "expected a mapping"));
  EXPECT_TRUE(fails_with(base_with(1, "name: [a, b]"), 1, "name", "expected a string"));
}

TEST(ScenarioErrors, IdsMustBeIntegers) {
  EXPECT_TRUE(fails_with(base_with(24, "  - {id: 1.5, x: 1, y: 1, z: 20}"), 24, "uavs[0].id",
                         "expected an integer, got '1.5'"));
  EXPECT_TRUE(fails_with(base_with(24, "  - {id: two, x: 1, y: 1, z: 20}"), 24, "uavs[0].id",
                         "expected an integer"));
  EXPECT_TRUE(fails_with(base_with(24, "  - {id: \"2\", x: 1, y: 1, z: 20}"), 24, "uavs[0].id",
                         "expected an integer, got the string \"2\""));
  EXPECT_TRUE(fails_with(base_with(24, "  - {id: 99999999999, x: 1, y: 1, z: 20}"), 24,
                         "uavs[0].id", "must be an integer in"));
  EXPECT_TRUE(fails_with(base_with(27, "  - {id: 1e0, x: 0, y: 0}"), 27, "targets[0].id",
                         "expected an integer"));
}

TEST(ScenarioErrors, YamlSyntaxErrorsCarryTheLine) {
  EXPECT_TRUE(fails_with(base_with(12, "  psi: [1, 1, 1"), 13, "", "YAML syntax error"));
  EXPECT_TRUE(fails_with(base_with(17, "  altitude: 20\n   bad: indentation"), 18, "",
                         "YAML syntax error"));
  EXPECT_TRUE(fails_with(base_with(5, "  J: ]"), 5, "", "YAML syntax error: illegal flow end"));
  EXPECT_TRUE(fails_with(base_with(5, "  J: \"bad \\q escape\""), 5, "", "unknown escape"));
}

TEST(ScenarioErrors, NotAScenarioDocument) {
  EXPECT_TRUE(fails_with("", 1, "", "empty scenario"));
  EXPECT_TRUE(fails_with("# only a comment\n", 1, "", "empty scenario"));
  EXPECT_TRUE(fails_with("- a\n- b\n", 1, "", "expected a mapping"));
  EXPECT_TRUE(fails_with(std::string(kBase) + "---\nname: second\n", 30, "",
                         "more than one YAML document"));
  // yaml-cpp 0.7's LoadAll never returned on this (found by fuzz/fuzz_scenario).
  EXPECT_TRUE(fails_with("{}, a", 1, "", "more than one YAML document"));
  EXPECT_TRUE(fails_with("{name: x}, [1]]", 1, "", "YAML syntax error: illegal flow end"));
}

TEST(ScenarioErrors, NonFiniteNumbers) {
  EXPECT_TRUE(fails_with(base_with(10, "  kappa: .inf"), 10, "params.kappa",
                         "must be a finite number, got .inf"));
  EXPECT_TRUE(fails_with(base_with(10, "  kappa: -.Inf"), 10, "params.kappa", "finite"));
  EXPECT_TRUE(fails_with(base_with(10, "  kappa: .nan"), 10, "params.kappa", "finite"));
  EXPECT_TRUE(fails_with(base_with(25, "  - {id: 1, x: 1e999, y: 0, z: 20}"), 25, "uavs[1].x",
                         "must be a finite number, got 1e999"));
  EXPECT_TRUE(fails_with(base_with(12, "  psi: [1, .nan, 1]"), 12, "params.psi[1]", "finite"));
}

TEST(ScenarioErrors, PhiOutsideTheOpenInterval) {
  for (const char* phi : {"0", "90", "95", "-10"}) {
    EXPECT_TRUE(fails_with(base_with(6, std::string("  phi_deg: ") + phi), 6, "params.phi_deg",
                           std::string("must lie in (0, 90) degrees, got ") + phi));
  }
}

TEST(ScenarioErrors, TimeStepAndDuration) {
  EXPECT_TRUE(fails_with(base_with(15, "  dt: 0"), 15, "params.dt", "must be > 0 s, got 0"));
  EXPECT_TRUE(fails_with(base_with(15, "  dt: -0.01"), 15, "params.dt", "must be > 0"));
  EXPECT_TRUE(fails_with(base_with(16, "  t_end: 0"), 16, "params.t_end", "must be > 0 s, got 0"));
  EXPECT_TRUE(fails_with(base_with(16, "  t_end: -5"), 16, "params.t_end", "must be > 0"));
}

TEST(ScenarioErrors, TEndNotAWholeNumberOfSteps) {
  EXPECT_TRUE(fails_with(base_with(16, "  t_end: 10.005"), 16, "params.t_end",
                         "must be a whole number of steps of dt = 0.01 s"));
  EXPECT_TRUE(fails_with(base_with(16, "  t_end: 0.004"), 16, "params.t_end", "whole number"));
  // Only dt given: dt is blamed.
  EXPECT_TRUE(fails_with(replace_first(base_without(16, 16), "  dt: 0.01", "  dt: 0.07"), 15,
                         "params.dt", "whole number"));
}

TEST(ScenarioErrors, MassAndInertia) {
  EXPECT_TRUE(fails_with(base_with(4, "  m: 0"), 4, "params.m", "must be > 0 kg, got 0"));
  EXPECT_TRUE(fails_with(base_with(5, "  J: -1"), 5, "params.J", "must be > 0 kg m^2, got -1"));
}

TEST(ScenarioErrors, GainK1) {
  EXPECT_TRUE(fails_with(base_with(7, "  k1: 0"), 7, "params.k1", "must be > 0"));
}

TEST(ScenarioErrors, GainK2NotHurwitz) {
  EXPECT_TRUE(fails_with(base_with(8, "  k2: 0"), 8, "params.k2", "Hurwitz"));
  EXPECT_TRUE(fails_with(base_with(8, "  k2: -1"), 8, "params.k2", "got -1"));
}

TEST(ScenarioErrors, ExplicitKNotHurwitz) {
  EXPECT_TRUE(fails_with(base_with(8, "  K: [[1, 0, 0], [0, -1, 0], [0, 0, -1]]"), 8, "params.K",
                         "must be Hurwitz"));
  EXPECT_TRUE(fails_with(base_with(8, "  K: [[-1, 0, 0], [0, -1, 0], [0, 0, 0]]"), 8, "params.K",
                         "must be Hurwitz"));
  // Complex pair 1 ± 2i.
  EXPECT_TRUE(fails_with(base_with(8, "  K: [[1, -2, 0], [2, 1, 0], [0, 0, -1]]"), 8, "params.K",
                         "2i"));
}

TEST(ScenarioErrors, RepulsionParameters) {
  EXPECT_TRUE(fails_with(base_with(11, "  rs: 0"), 11, "params.rs", "must be > 0 m, got 0"));
  EXPECT_TRUE(fails_with(base_with(10, "  kappa: -0.5"), 10, "params.kappa",
                         "must be >= 0 1/s^2, got -0.5"));
  EXPECT_TRUE(fails_with(base_with(14, "  S: -1"), 14, "params.S", "must be >= 0 m, got -1"));
}

TEST(ScenarioErrors, SearchArea) {
  EXPECT_TRUE(fails_with(base_with(18, "  D: {l: 0, w: 40}"), 18, "params.D.l", "must be > 0 m"));
  EXPECT_TRUE(fails_with(base_with(18, "  D:\n    l: 40\n    w: -5"), 20, "params.D.w",
                         "must be > 0 m, got -5"));
}

TEST(ScenarioErrors, RadiiFloorAndTolerance) {
  EXPECT_TRUE(fails_with(base_with(19, "  collision_radius: -1"), 19, "params.collision_radius",
                         "must be >= 0"));
  EXPECT_TRUE(fails_with(base_with(20, "  rz_min: -1"), 20, "params.rz_min", "must be >= 0"));
  EXPECT_TRUE(fails_with(base_with(21, "  converge_tol: 0"), 21, "params.converge_tol",
                         "must be > 0"));
}

TEST(ScenarioErrors, AltitudeNotAboveFloor) {
  EXPECT_TRUE(fails_with(base_with(17, "  altitude: 1"), 17, "params.altitude",
                         "must be above rz_min = 1 m, got 1"));
  // Only rz_min given: it is the one blamed.
  EXPECT_TRUE(fails_with(replace_first(base_without(17, 17), "  rz_min: 1", "  rz_min: 25"), 19,
                         "params.rz_min", "must be below the commanded altitude 20 m"));
}

TEST(ScenarioErrors, UavAltitudeCommandNotAboveFloor) {
  EXPECT_TRUE(fails_with(
      base_with(25, "  - {id: 1, x: -100, y: -100, z: 20, altitude_cmd: 0.5}"), 25,
      "uavs[1].altitude_cmd", "commanded altitude must be above rz_min = 1 m, got 0.5"));
}

TEST(ScenarioErrors, UavStartingAltitudeNotAboveFloor) {
  EXPECT_TRUE(fails_with(base_with(24, "  - {id: 2, x: 100, y: 100, z: 1}"), 24, "uavs[0].z",
                         "starting altitude must be above rz_min = 1 m, got 1"));
  EXPECT_TRUE(fails_with(base_with(24, "  - {id: 2, x: 100, y: 100, z: 0}"), 24, "uavs[0].z",
                         "got 0"));
}

TEST(ScenarioErrors, DuplicateUavIds) {
  EXPECT_TRUE(fails_with(base_with(25, "  - {id: 2, x: -100, y: -100, z: 20}"), 25, "uavs[1].id",
                         "duplicate UAV id 2 (also used by uavs[0] on line 24)"));
}

TEST(ScenarioErrors, DuplicateTargetIds) {
  EXPECT_TRUE(fails_with(base_with(28, "  - {id: 1, x: 5, y: 6}"), 28, "targets[1].id",
                         "duplicate target id 1 (also used by targets[0] on line 27)"));
}

TEST(ScenarioErrors, EmptyUavList) {
  EXPECT_TRUE(fails_with(replace_first(base_without(24, 25), "uavs:", "uavs: []"), 23, "uavs",
                         "must list at least one UAV"));
  EXPECT_TRUE(fails_with(base_without(24, 25), 23, "uavs", "expected a sequence of UAVs"));
}

TEST(ScenarioErrors, EmptyTargetList) {
  EXPECT_TRUE(fails_with(replace_first(base_without(27, 28), "targets:", "targets: []"), 26,
                         "targets", "must list at least one target"));
  EXPECT_TRUE(fails_with(base_without(27, 28), 26, "targets", "expected a sequence of targets"));
}

TEST(ScenarioErrors, NegativeCircleRadius) {
  EXPECT_TRUE(fails_with(
      base_with(28, "  - {id: 0, x: 5, y: 6, motion: {type: circle, radius: -30, omega: 0.05}}"),
      28, "targets[1].motion.radius", "circle radius must be >= 0 m, got -30"));
}

TEST(ScenarioErrors, BlockStyleLinesPointAtTheValue) {
  const std::string text = R"(uavs:
  - id: 1
    x: 0
    y: 0
    z: 20
  - id: 2
    x: 10
    y: 0
    z: 20
    theta_deg: "east"
targets:
  - id: 1
    x: 0
    y: 0
)";
  EXPECT_TRUE(fails_with(text, 10, "uavs[1].theta_deg", "expected a number"));
}

// ---------------------------------------------------------------------------------------
// Overrides (--set key=value)
// ---------------------------------------------------------------------------------------

TEST(ScenarioOverrides, ParseOverride) {
  const ParamOverride o = parse_override("kappa=3");
  EXPECT_EQ(o.key, "kappa");
  EXPECT_EQ(o.value, "3");
  const ParamOverride p = parse_override(" psi = [1, 2, 3] ");
  EXPECT_EQ(p.key, "psi");
  EXPECT_EQ(p.value, "[1, 2, 3]");
  EXPECT_EQ(parse_override("name=a=b").value, "a=b");
  try {
    parse_override("kappa");
    FAIL() << "no ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), "--set");
    EXPECT_EQ(e.line(), 0);
    EXPECT_NE(std::string(e.what()).find("key=value"), std::string::npos);
  }
  EXPECT_THROW(parse_override("=3"), ScenarioError);
}

TEST(ScenarioOverrides, Kappa) {
  const Scenario s = parse_scenario(kBase, kFile, {parse_override("kappa=3")});
  EXPECT_EQ(s.params.kappa, 3.0);
}

TEST(ScenarioOverrides, RepulsionEnumeration) {
  const Scenario s = parse_scenario(kBase, kFile, {{"repulsion", "altitude"}});
  EXPECT_EQ(s.params.repulsion, RepulsionProfile::kAltitude);
  EXPECT_EQ(parse_scenario(kBase, kFile, {{"psi_mode", "antisymmetric"}}).params.psi_mode,
            PsiMode::kAntisymmetric);
  EXPECT_EQ(parse_scenario(kBase, kFile, {{"assignment", "optimal"}}).params.assignment,
            AssignmentMethod::kOptimal);
}

TEST(ScenarioOverrides, NestedAreaKeys) {
  Scenario s = parse_scenario(kBase, kFile, {{"D.l", "100"}});
  EXPECT_EQ(s.params.D_l, 100.0);
  EXPECT_EQ(s.params.D_w, 40.0);
  // Also when the file has no D (or no params) at all.
  s = parse_scenario(base_without(3, 22), kFile, {{"D.w", "75"}, {"params.kappa", "0.5"}});
  EXPECT_EQ(s.params.D_w, 75.0);
  EXPECT_EQ(s.params.D_l, 40.0);
  EXPECT_EQ(s.params.kappa, 0.5);
}

TEST(ScenarioOverrides, PsiAndK) {
  Scenario s = parse_scenario(kBase, kFile, {{"psi", "1,2,3"}});
  EXPECT_EQ(s.params.psi, (std::array<double, 3>{1.0, 2.0, 3.0}));
  s = parse_scenario(kBase, kFile, {{"psi", "[0.5, -1, 2e1]"}});
  EXPECT_EQ(s.params.psi, (std::array<double, 3>{0.5, -1.0, 20.0}));
  s = parse_scenario(kBase, kFile, {{"K", "-1,0,0, 0,-2,0, 0,0,-3"}});
  ASSERT_TRUE(s.params.K.has_value());
  EXPECT_EQ(s.params.gain_matrix(), Eigen::Vector3d(-1, -2, -3).asDiagonal().toDenseMatrix());
  s = parse_scenario(kBase, kFile, {{"K", "[[-1,1,0],[0,-1,0],[0,0,-1]]"}});
  EXPECT_EQ((*s.params.K)(0, 1), 1.0);
}

TEST(ScenarioOverrides, FlowStyleParams) {
  const std::string text = R"(params: {repulsion: none, t_end: 2, D: {l: 40, w: 40}}
uavs: [{id: 1, x: 0, y: 0, z: 20}]
targets: [{id: 1, x: 0, y: 0}]
)";
  const Scenario s =
      parse_scenario(text, kFile, {{"t_end", "1.05"}, {"D.w", "10"}, {"kappa", "1"}});
  EXPECT_EQ(s.params.num_steps(), 105);
  EXPECT_EQ(s.params.D_l, 40.0);
  EXPECT_EQ(s.params.D_w, 10.0);
  EXPECT_EQ(s.params.kappa, 1.0);
  EXPECT_EQ(s.params.repulsion, RepulsionProfile::kNone);
  EXPECT_TRUE(fails_with(text, 0, "params.psi", "expected 3 numbers [x, y, z], got 1 item",
                         {{"psi", "1 1 1"}}, "--set"));
}

TEST(ScenarioOverrides, LaterOverrideWins) {
  const Scenario s = parse_scenario(kBase, kFile, {{"kappa", "3"}, {"kappa", "4"}});
  EXPECT_EQ(s.params.kappa, 4.0);
}

TEST(ScenarioOverrides, UnknownKeyRejected) {
  EXPECT_TRUE(fails_with(kBase, 0, "kapa",
                         "unknown parameter 'kapa' (did you mean 'kappa'?); known: m, J, phi_deg, "
                         "k1, k2, K, repulsion, kappa, rs, psi, psi_mode, S, dt, t_end, altitude, "
                         "D.l, D.w, collision_radius, rz_min, converge_tol, assignment",
                         {{"kapa", "3"}}, "--set"));
  EXPECT_TRUE(fails_with(kBase, 0, "params.D.x", "(did you mean 'D.l'?)", {{"params.D.x", "3"}},
                         "--set"));
  EXPECT_TRUE(fails_with(kBase, 0, "D", "unknown parameter", {{"D", "{l: 1, w: 2}"}}, "--set"));
  EXPECT_TRUE(fails_with(kBase, 0, "uavs", "unknown parameter", {{"uavs", "[]"}}, "--set"));
}

TEST(ScenarioOverrides, BadValueRejectedWithKey) {
  EXPECT_TRUE(fails_with(kBase, 0, "params.kappa",
                         "expected a number, got 'abc' (from --set kappa=abc, applied to x.yaml)",
                         {{"kappa", "abc"}}, "--set"));
  EXPECT_TRUE(fails_with(kBase, 0, "params.kappa", "must be >= 0", {{"kappa", "-1"}}, "--set"));
  EXPECT_TRUE(fails_with(kBase, 0, "params.phi_deg", "must lie in (0, 90) degrees, got 95",
                         {{"phi_deg", "95"}}, "--set"));
  EXPECT_TRUE(fails_with(kBase, 0, "params.repulsion", "must be one of none, gaussian3d, altitude",
                         {{"repulsion", "strong"}}, "--set"));
  EXPECT_TRUE(fails_with(kBase, 0, "params.D.l", "must be > 0", {{"D.l", "0"}}, "--set"));
  EXPECT_TRUE(fails_with(kBase, 0, "params.psi", "expected 3 numbers", {{"psi", "1,2"}}, "--set"));
  EXPECT_TRUE(fails_with(kBase, 0, "params.psi[2]", "expected a number", {{"psi", "1,2,x"}},
                         "--set"));
  EXPECT_TRUE(fails_with(kBase, 0, "params.psi", "empty item", {{"psi", "1,,2"}}, "--set"));
  EXPECT_TRUE(fails_with(kBase, 0, "params.K", "expected 9 comma-separated numbers",
                         {{"K", "1,2,3"}}, "--set"));
  EXPECT_TRUE(fails_with(kBase, 0, "params.K", "must be Hurwitz", {{"K", "1,0,0,0,1,0,0,0,1"}},
                         "--set"));
  EXPECT_TRUE(fails_with(kBase, 0, "params.kappa", "empty value",
                         {{"kappa", ""}}, "--set"));
  EXPECT_TRUE(fails_with(kBase, 0, "params.kappa", "expected a single value",
                         {{"kappa", "[1, 2]"}}, "--set"));
  EXPECT_TRUE(fails_with(kBase, 0, "params.kappa", "cannot parse value", {{"kappa", "\"3"}},
                         "--set"));
  // A cross-check that an override breaks blames the override.
  EXPECT_TRUE(fails_with(kBase, 0, "params.dt", "whole number", {{"dt", "0.03"}}, "--set"));
  EXPECT_TRUE(fails_with(kBase, 0, "params.rz_min", "below the commanded altitude",
                         {{"rz_min", "30"}}, "--set"));
}

// ---------------------------------------------------------------------------------------
// The parameter table (common/scenario_params.hpp)
// ---------------------------------------------------------------------------------------

TEST(ScenarioParamTable, RowsAreConsistent) {
  std::set<std::string_view> keys;
  for (const ParamDescriptor& d : scenario_param_table()) {
    SCOPED_TRACE(std::string(d.key));
    EXPECT_TRUE(keys.insert(d.key).second) << "duplicate key";
    EXPECT_EQ(find_param(d.key), &d);
    EXPECT_FALSE(d.description.empty());
    EXPECT_EQ(d.number != nullptr, d.type == ParamType::kNumber);
    EXPECT_EQ(d.choice != nullptr, d.type == ParamType::kChoice);
    EXPECT_EQ(d.vector3 != nullptr, d.type == ParamType::kVector3);
    EXPECT_EQ(d.matrix3 != nullptr, d.type == ParamType::kMatrix3);
    EXPECT_EQ(d.optional_number != nullptr, d.type == ParamType::kOptionalNumber);
    if (d.rule == ParamRule::kPositive || d.rule == ParamRule::kNonNegative ||
        d.rule == ParamRule::kOpenRange || d.rule == ParamRule::kLeftOpenRange) {
      EXPECT_TRUE(d.type == ParamType::kNumber || d.type == ParamType::kOptionalNumber);
    }
    if (d.rule == ParamRule::kHurwitz) {
      EXPECT_EQ(d.type, ParamType::kMatrix3);
    }
    if (d.rule == ParamRule::kOpenRange) {
      EXPECT_LT(d.lo, d.hi);
    }
    EXPECT_LE(std::count(d.key.begin(), d.key.end(), '.'), 1) << "one level of nesting";
  }
  EXPECT_EQ(find_param("D"), nullptr);
  EXPECT_EQ(find_param("kapa"), nullptr);
}

TEST(ScenarioParamTable, KeyLists) {
  using Keys = std::vector<std::string_view>;
  EXPECT_EQ(param_keys_under(""),
            (Keys{"m", "J", "phi_deg", "k1", "k2", "K", "repulsion", "kappa", "rs", "psi",
                  "psi_mode", "S", "dt", "t_end", "altitude", "D", "collision_radius", "rz_min",
                  "converge_tol", "assignment", "failsafe", "row_age_limit", "limits",
                  "obstacle", "stuck"}));
  EXPECT_EQ(param_keys_under("limits"), (Keys{"v_min", "v_max", "omega_max", "vz_max", "u1_max",
                                              "u2_max", "u3_max", "governor"}));
  EXPECT_EQ(param_keys_under("D"), (Keys{"l", "w"}));
  EXPECT_EQ(param_keys_under("failsafe"), (Keys{"timeout", "k_v", "k_omega", "k_z", "d_z"}));
  EXPECT_EQ(param_keys_under("kappa"), Keys{});
  const Keys overrides = param_override_keys();
  ASSERT_EQ(overrides.size(), scenario_param_table().size());
  EXPECT_EQ(overrides[15], "D.l");
  EXPECT_EQ(overrides[16], "D.w");
}

TEST(ScenarioParamTable, ChoicesMatchToString) {
  ScenarioParams p;
  const ParamDescriptor* rows[] = {find_param("repulsion"), find_param("psi_mode"),
                                   find_param("assignment")};
  for (const ParamDescriptor* d : rows) {
    ASSERT_NE(d, nullptr);
    for (std::size_t i = 0; i < d->choice->names.size(); ++i) {
      d->choice->set(p, i);
      EXPECT_EQ(d->choice->get(p), i);
      EXPECT_EQ(param_value_yaml(*d, p), d->choice->names[i]);
    }
  }
  for (const auto r : {RepulsionProfile::kNone, RepulsionProfile::kGaussian3d,
                       RepulsionProfile::kAltitude}) {
    p.repulsion = r;
    EXPECT_EQ(param_value_yaml(*rows[0], p), to_string(r));
  }
  for (const auto m : {PsiMode::kPaper, PsiMode::kAntisymmetric}) {
    p.psi_mode = m;
    EXPECT_EQ(param_value_yaml(*rows[1], p), to_string(m));
  }
  for (const auto a : {AssignmentMethod::kGreedy, AssignmentMethod::kOptimal}) {
    p.assignment = a;
    EXPECT_EQ(param_value_yaml(*rows[2], p), to_string(a));
  }
}

TEST(ScenarioParamTable, EveryParameterCanBeSetByOverride) {
  // A valid value other than kBase's for every row, as --set text and as written back.
  const std::map<std::string_view, std::pair<std::string, std::string>> values = {
      {"m", {"2", "2"}},
      {"J", {"3", "3"}},
      {"phi_deg", {"60", "60"}},
      {"k1", {"2", "2"}},
      {"k2", {"3", "3"}},
      {"K", {"-1,0,0, 0,-2,0, 0,0,-3", "[[-1, 0, 0], [0, -2, 0], [0, 0, -3]]"}},
      {"repulsion", {"altitude", "altitude"}},
      {"kappa", {"4", "4"}},
      {"rs", {"5", "5"}},
      {"psi", {"[1, 2, 3]", "[1, 2, 3]"}},
      {"psi_mode", {"antisymmetric", "antisymmetric"}},
      {"S", {"6", "6"}},
      {"dt", {"0.02", "0.02"}},
      {"t_end", {"4", "4"}},
      {"altitude", {"30", "30"}},
      {"D.l", {"50", "50"}},
      {"D.w", {"60", "60"}},
      {"collision_radius", {"1.5", "1.5"}},
      {"rz_min", {"2", "2"}},
      {"converge_tol", {"0.5", "0.5"}},
      {"assignment", {"optimal", "optimal"}},
      {"failsafe.timeout", {"0.25", "0.25"}},
      {"failsafe.k_v", {"1", "1"}},
      {"failsafe.k_omega", {"3", "3"}},
      {"failsafe.k_z", {"4", "4"}},
      {"failsafe.d_z", {"5", "5"}},
      {"row_age_limit", {"0.2", "0.2"}},
      {"limits.v_min", {"-1", "-1"}},
      {"limits.v_max", {"30", "30"}},
      {"limits.omega_max", {"1.5", "1.5"}},
      {"limits.vz_max", {"4", "4"}},
      {"limits.u1_max", {"9", "9"}},
      {"limits.u2_max", {"2.5", "2.5"}},
      {"limits.u3_max", {"6", "6"}},
      {"limits.governor", {"1", "1"}},
      {"obstacle.kappa", {"3", "3"}},
      {"obstacle.rs", {"7", "7"}},
      {"obstacle.clearance", {"1", "1"}},
      {"stuck.time", {"5", "5"}},
      {"stuck.progress", {"2", "2"}},
  };
  const Scenario base = parse_scenario(kBase, kFile);
  EXPECT_EQ(values.size(), scenario_param_table().size()) << "a row without a test value";
  for (const ParamDescriptor& d : scenario_param_table()) {
    SCOPED_TRACE(std::string(d.key));
    const auto it = values.find(d.key);
    ASSERT_NE(it, values.end());
    const Scenario s = parse_scenario(kBase, kFile, {{std::string(d.key), it->second.first}});
    EXPECT_EQ(param_value_yaml(d, s.params), it->second.second);
    EXPECT_NE(param_value_yaml(d, s.params), param_value_yaml(d, base.params));
  }
}

TEST(ScenarioParamTable, ReferenceMarkdown) {
  const std::string md = param_reference_markdown();
  const std::vector<std::string> lines = split_lines(md);
  ASSERT_EQ(lines.size(), scenario_param_table().size() + 2);  // header, rule, one per row
  for (const std::string& line : lines) {
    EXPECT_EQ(std::count(line.begin(), line.end(), '|'), 7) << line;
  }
  EXPECT_NE(md.find("| `kappa` | number | 1/s^2 | `2` | >= 0 | "), std::string::npos) << md;
  EXPECT_NE(md.find("| `K` | 3×3 numbers |  | unset | Hurwitz | "), std::string::npos) << md;
  EXPECT_NE(md.find("| `psi` | 3 numbers | m | `[1, 1, 1]` |  | "), std::string::npos) << md;
  EXPECT_NE(md.find("`none`, `gaussian3d`, `altitude`"), std::string::npos) << md;
}

TEST(ScenarioParamTable, DocsHoldTheRenderedReference) {
  const std::string doc = read_file(SWARM_DOCS_SCENARIOS_MD);
  const std::string begin = "<!-- params:begin -->\n", end = "<!-- params:end -->";
  const std::size_t b = doc.find(begin);
  const std::size_t e = doc.find(end);
  ASSERT_NE(b, std::string::npos) << SWARM_DOCS_SCENARIOS_MD << " lacks " << begin;
  ASSERT_NE(e, std::string::npos) << SWARM_DOCS_SCENARIOS_MD << " lacks " << end;
  ASSERT_LT(b, e);
  EXPECT_EQ(doc.substr(b + begin.size(), e - b - begin.size()), param_reference_markdown())
      << "docs/scenarios.md is out of date: put the text above (`swarm params` prints it) "
         "between the markers";
}

// ---------------------------------------------------------------------------------------
// Small helpers
// ---------------------------------------------------------------------------------------

TEST(ScenarioHelpers, ToStringAndGainMatrix) {
  EXPECT_EQ(to_string(RepulsionProfile::kNone), "none");
  EXPECT_EQ(to_string(RepulsionProfile::kGaussian3d), "gaussian3d");
  EXPECT_EQ(to_string(RepulsionProfile::kAltitude), "altitude");
  EXPECT_EQ(to_string(PsiMode::kPaper), "paper");
  EXPECT_EQ(to_string(PsiMode::kAntisymmetric), "antisymmetric");
  ScenarioParams p;
  p.k2 = 3.0;
  EXPECT_EQ(p.gain_matrix(), -3.0 * Eigen::Matrix3d::Identity());
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity() * -0.5;
  p.K = K;
  EXPECT_EQ(p.gain_matrix(), K);
  p.t_end = 0.3;
  p.dt = 0.1;
  EXPECT_EQ(p.num_steps(), 3);
}


// ---------------------------------------------------------------------------------------
// Run-size limits (common/limits.hpp)
// ---------------------------------------------------------------------------------------

TEST(ScenarioLimits, SmallestDtNamesDt) {
  EXPECT_TRUE(fails_with(base_with(15, "  dt: 0.00005"), 15, "params.dt",
                         "must be at least 0.0001 s"));
  EXPECT_NO_THROW(parse_scenario(base_with(15, "  dt: 0.0001"), kFile));
}

TEST(ScenarioLimits, TicksPerRunNamesTEnd) {
  // dt 0.01: t_end 99999.99 is 9999999 steps + tick 0 = kMaxTicks; one step more is refused.
  EXPECT_NO_THROW(parse_scenario(base_with(16, "  t_end: 99999.99"), kFile));
  EXPECT_TRUE(fails_with(base_with(16, "  t_end: 100000"), 16, "params.t_end",
                         "a run has at most 10000000 ticks"));
  EXPECT_TRUE(fails_with(base_with(16, "  t_end: 1e300"), 16, "params.t_end", "too many"));
}

TEST(ScenarioLimits, FileSizeIsCheckedBeforeReading) {
  const fs::path dir = fs::temp_directory_path() / ("swarm_limits_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path big = dir / "big.yaml";
  {
    std::ofstream out(big, std::ios::binary);
    out << kBase;
  }
  fs::resize_file(big, limits::kMaxFileBytes + 1);  // sparse: no 64 MiB written
  try {
    load_scenario(big.string());
    ADD_FAILURE() << "a file over kMaxFileBytes was loaded";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("a scenario file has at most 67108864"), std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}

TEST(ScenarioLimits, DocsHoldTheRenderedTable) {
  const std::string doc = read_file(SWARM_DOCS_SCENARIOS_MD);
  const std::string begin = "<!-- limits:begin -->\n", end = "<!-- limits:end -->";
  const std::size_t b = doc.find(begin);
  const std::size_t e = doc.find(end);
  ASSERT_NE(b, std::string::npos) << SWARM_DOCS_SCENARIOS_MD << " lacks " << begin;
  ASSERT_NE(e, std::string::npos) << SWARM_DOCS_SCENARIOS_MD << " lacks " << end;
  EXPECT_EQ(doc.substr(b + begin.size(), e - b - begin.size()), limits_reference_markdown())
      << "docs/scenarios.md is out of date: put the text above between the limits markers";
}

}  // namespace
}  // namespace swarm
