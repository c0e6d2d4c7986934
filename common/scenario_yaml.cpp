#include "common/scenario_yaml.hpp"

#include <charconv>
#include <sstream>

namespace swarm {
namespace {

std::string num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, r.ptr);
  return s;
}

// YAML double-quoted scalar: escape backslash, quote and control characters.
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

const char* motion_name(TargetMotionSpec::Type t) {
  switch (t) {
    case TargetMotionSpec::Type::kStatic: return "static";
    case TargetMotionSpec::Type::kConstantVelocity: return "constant_velocity";
    case TargetMotionSpec::Type::kCircle: return "circle";
  }
  return "static";
}

}  // namespace

std::string scenario_to_yaml(const Scenario& s) {
  const ScenarioParams& p = s.params;
  std::ostringstream y;
  y << "name: " << quoted(s.name) << "\n";
  y << "description: " << quoted(s.description) << "\n";
  y << "params:\n";
  y << "  m: " << num(p.m) << "\n  J: " << num(p.J) << "\n  phi_deg: " << num(p.phi_deg) << "\n";
  y << "  k1: " << num(p.k1) << "\n  k2: " << num(p.k2) << "\n";
  if (p.K) {
    y << "  K: [";
    for (int r = 0; r < 3; ++r) {
      y << (r ? ", " : "") << "[" << num((*p.K)(r, 0)) << ", " << num((*p.K)(r, 1)) << ", "
        << num((*p.K)(r, 2)) << "]";
    }
    y << "]\n";
  }
  y << "  repulsion: " << to_string(p.repulsion) << "\n  kappa: " << num(p.kappa)
    << "\n  rs: " << num(p.rs) << "\n  psi: [" << num(p.psi[0]) << ", " << num(p.psi[1]) << ", "
    << num(p.psi[2]) << "]\n  psi_mode: " << to_string(p.psi_mode) << "\n  S: " << num(p.S)
    << "\n  dt: " << num(p.dt) << "\n  t_end: " << num(p.t_end)
    << "\n  altitude: " << num(p.altitude) << "\n  D: {l: " << num(p.D_l) << ", w: " << num(p.D_w)
    << "}\n  collision_radius: " << num(p.collision_radius) << "\n  rz_min: " << num(p.rz_min)
    << "\n  converge_tol: " << num(p.converge_tol) << "\n  assignment: " << to_string(p.assignment)
    << "\n";
  y << "uavs:\n";
  for (const UavSpec& u : s.uavs) {
    y << "  - {id: " << u.id << ", x: " << num(u.x) << ", y: " << num(u.y) << ", z: " << num(u.z)
      << ", theta_deg: " << num(u.theta_deg) << ", v: " << num(u.v) << ", omega: " << num(u.omega)
      << ", vz: " << num(u.vz) << ", altitude_cmd: " << num(u.altitude_cmd) << "}\n";
  }
  y << "targets:\n";
  for (const TargetSpec& t : s.targets) {
    y << "  - {id: " << t.id << ", x: " << num(t.x) << ", y: " << num(t.y) << ", z: " << num(t.z)
      << ", motion: {type: " << motion_name(t.motion.type);
    if (t.motion.type == TargetMotionSpec::Type::kConstantVelocity) {
      y << ", vx: " << num(t.motion.vx) << ", vy: " << num(t.motion.vy);
    } else if (t.motion.type == TargetMotionSpec::Type::kCircle) {
      y << ", radius: " << num(t.motion.radius) << ", omega: " << num(t.motion.omega)
        << ", phase_deg: " << num(t.motion.phase_deg);
    }
    y << "}}\n";
  }
  return y.str();
}

}  // namespace swarm
