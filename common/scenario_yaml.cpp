#include "common/scenario_yaml.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "common/scenario_params.hpp"
#include "common/vehicle_limits.hpp"

namespace swarm {
namespace {


const char* motion_name(TargetMotionSpec::Type t) {
  switch (t) {
    case TargetMotionSpec::Type::kStatic: return "static";
    case TargetMotionSpec::Type::kConstantVelocity: return "constant_velocity";
    case TargetMotionSpec::Type::kCircle: return "circle";
  }
  return "static";
}

std::string num(double v) { return shortest_number(v); }

void write_motion(std::ostringstream& y, const TargetMotionSpec& m) {
  y << "{type: " << motion_name(m.type);
  if (m.type == TargetMotionSpec::Type::kConstantVelocity) {
    y << ", vx: " << num(m.vx) << ", vy: " << num(m.vy);
  } else if (m.type == TargetMotionSpec::Type::kCircle) {
    y << ", radius: " << num(m.radius) << ", omega: " << num(m.omega)
      << ", phase_deg: " << num(m.phase_deg);
  }
  y << "}";
}

/// The `params:` block from the parameter table: one line per key, a nested group
/// (D.l, D.w: adjacent rows) as one flow mapping, an unset optional left out.
void write_params(std::ostringstream& y, const ScenarioParams& p) {
  const auto table = scenario_param_table();
  for (std::size_t i = 0; i < table.size();) {
    const std::string_view key = table[i].key;
    const std::size_t dot = key.find('.');
    if (dot == std::string_view::npos) {
      const std::string value = param_value_yaml(table[i], p);
      if (!value.empty()) y << "  " << key << ": " << value << "\n";
      ++i;
      continue;
    }
    const std::string_view parent = key.substr(0, dot + 1);  // "D."
    std::string group;  // unset optional members left out, an all-unset group too
    for (; i < table.size() && table[i].key.starts_with(parent); ++i) {
      const std::string value = param_value_yaml(table[i], p);
      if (value.empty()) continue;
      group += (group.empty() ? "" : ", ") + std::string(table[i].key.substr(parent.size())) +
               ": " + value;
    }
    if (!group.empty()) y << "  " << key.substr(0, dot) << ": {" << group << "}\n";
  }
}

}  // namespace

std::string scenario_to_yaml(const Scenario& s) {
  std::ostringstream y;
  y << "name: " << yaml_quoted(s.name) << "\n";
  y << "description: " << yaml_quoted(s.description) << "\n";
  y << "params:\n";
  write_params(y, s.params);
  y << "uavs:\n";
  for (const UavSpec& u : s.uavs) {
    y << "  - {id: " << u.id << ", x: " << num(u.x) << ", y: " << num(u.y) << ", z: " << num(u.z)
      << ", theta_deg: " << num(u.theta_deg) << ", v: " << num(u.v) << ", omega: " << num(u.omega)
      << ", vz: " << num(u.vz) << ", altitude_cmd: " << num(u.altitude_cmd);
    if (u.limits.any()) {  // only the keys it gives: the rest still come from params.limits
      std::string own;
      for (const LimitKey& k : limit_keys()) {
        if (const std::optional<double>& value = u.limits.*k.member) {
          own += (own.empty() ? "" : ", ") + std::string(k.key) + ": " + num(*value);
        }
      }
      y << ", limits: {" << own << "}";
    }
    y << "}\n";
  }
  y << "targets:\n";
  for (const TargetSpec& t : s.targets) {
    y << "  - {id: " << t.id << ", x: " << num(t.x) << ", y: " << num(t.y) << ", z: " << num(t.z)
      << ", motion: ";
    write_motion(y, t.motion);
    y << "}\n";
  }
  if (!s.obstacles.empty()) {
    y << "obstacles:\n";
    for (const ObstacleSpec& o : s.obstacles) {
      const bool sphere = o.shape == ObstacleSpec::Shape::kSphere;
      y << "  - {id: " << o.id << ", shape: " << (sphere ? "sphere" : "cylinder")
        << ", x: " << num(o.x) << ", y: " << num(o.y);
      if (sphere) y << ", z: " << num(o.z);
      y << ", radius: " << num(o.radius);
      if (!sphere) y << ", height: " << num(o.height);
      y << ", clearance: " << num(o.clearance) << ", motion: ";
      write_motion(y, o.motion);
      y << "}\n";
    }
  }
  if (s.links) {
    const LinkParams& l = *s.links;
    y << "links: {loss: " << num(l.loss) << ", delay_ticks: " << l.delay_ticks;
    if (!std::isinf(l.range_m)) y << ", range_m: " << num(l.range_m);
    y << ", seed: " << l.seed << "}\n";
  }
  return y.str();
}

std::string yaml_quoted(std::string_view text) {
  std::string out = "\"";
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

}  // namespace swarm
