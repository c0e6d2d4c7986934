#include "viewer/page_data.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/scenario_params.hpp"
#include "common/target_motion.hpp"
#include "viewer/page_template.hpp"

namespace swarm::viewer {

using nlohmann::json;

namespace {

std::string base64(const void* data, std::size_t bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((bytes + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes; i += 3) {
    const unsigned v = (p[i] << 16) | (p[i + 1] << 8) | p[i + 2];
    for (int s : {18, 12, 6, 0}) out += kAlphabet[(v >> s) & 63];
  }
  if (i < bytes) {
    const unsigned v = (p[i] << 16) | (i + 1 < bytes ? p[i + 1] << 8 : 0);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < bytes ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

json target_json(const TargetSpec& t) {
  static constexpr const char* kTypes[] = {"static", "constant_velocity", "circle"};
  return {{"id", t.id}, {"z", t.z}, {"motion", kTypes[static_cast<int>(t.motion.type)]}};
}

// An obstacle as the page draws it (MODEL.md §12): the page moves it with its motion.
json obstacle_json(const ObstacleSpec& o) {
  static constexpr const char* kTypes[] = {"static", "constant_velocity", "circle"};
  const TargetMotionSpec& m = o.motion;
  return {{"id", o.id},
          {"shape", o.shape == ObstacleSpec::Shape::kSphere ? "sphere" : "cylinder"},
          {"x", o.x}, {"y", o.y}, {"z", o.z}, {"radius", o.radius}, {"height", o.height},
          {"clearance", o.clearance},
          {"motion", {{"type", kTypes[static_cast<int>(m.type)]}, {"vx", m.vx}, {"vy", m.vy},
                      {"radius", m.radius}, {"omega", m.omega}, {"phase_deg", m.phase_deg}}}};
}

json params_json(const Scenario& scenario) {
  json rows = json::array();
  for (const ParamDescriptor& d : scenario_param_table()) {
    const std::string value = param_value_yaml(d, scenario.params);
    if (value.empty()) continue;
    rows.push_back({std::string(d.key), value, std::string(d.unit)});
  }
  return rows;
}

}  // namespace

json scenario_page_data(const Scenario& scenario) {
  json uav_ids = json::array();
  for (const UavSpec& u : scenario.uavs) uav_ids.push_back(u.id);
  json target_list = json::array();
  for (const TargetSpec& t : scenario.targets) target_list.push_back(target_json(t));
  json obstacle_list = json::array();
  for (const ObstacleSpec& o : scenario.obstacles) obstacle_list.push_back(obstacle_json(o));
  return {
      {"scenario", {{"name", scenario.name}, {"description", scenario.description}, {"source", scenario.source}}},
      {"params", params_json(scenario)},
      {"dt", scenario.params.dt},
      {"t_end", scenario.params.t_end},
      {"area", {{"l", scenario.params.D_l}, {"w", scenario.params.D_w}}},
      {"collision_radius", scenario.params.collision_radius},
      {"uavs", uav_ids},
      {"targets", target_list},
      {"obstacles", obstacle_list},
  };
}

std::string base64_int32(const std::vector<std::int32_t>& values) {
  std::vector<unsigned char> bytes(values.size() * 4);
  for (std::size_t i = 0; i < values.size(); ++i) {
    const auto u = static_cast<std::uint32_t>(values[i]);
    for (int b = 0; b < 4; ++b) bytes[i * 4 + b] = static_cast<unsigned char>((u >> (8 * b)) & 0xff);
  }
  return base64(bytes.data(), bytes.size());
}

// A sweep over x: pairs further apart in x than the best so far are not looked at.
double min_separation(const std::vector<double>& x, const std::vector<double>& y,
                      const std::vector<double>& z, const std::vector<char>& active,
                      std::vector<std::size_t>& order) {
  order.clear();
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (active[i]) order.push_back(i);
  }
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < order.size(); ++a) {
    const std::size_t i = order[a];
    for (std::size_t b = a + 1; b < order.size(); ++b) {
      const std::size_t j = order[b];
      const double dx = x[j] - x[i];
      if (dx >= best) break;
      const double d = std::sqrt(dx * dx + (y[j] - y[i]) * (y[j] - y[i]) + (z[j] - z[i]) * (z[j] - z[i]));
      best = std::min(best, d);
    }
  }
  return best;
}

void append_target_positions(const Scenario& scenario, double t, std::vector<std::int32_t>& out) {
  const TargetField field = evaluate_targets(scenario, t);
  for (const TargetKinematics& tk : field.targets) {
    out.push_back(static_cast<std::int32_t>(std::lround(tk.pos.x() * 100.0)));
    out.push_back(static_cast<std::int32_t>(std::lround(tk.pos.y() * 100.0)));
  }
  out.push_back(static_cast<std::int32_t>(std::lround(field.centroid.pos.x() * 100.0)));
  out.push_back(static_cast<std::int32_t>(std::lround(field.centroid.pos.y() * 100.0)));
}

int target_id_of_index(const Scenario& scenario, int index) {
  if (index < 0 || static_cast<std::size_t>(index) >= scenario.targets.size()) return -1;
  return scenario.targets[static_cast<std::size_t>(index)].id;
}

json assignment_changes(const std::vector<int>& assigned, std::size_t n) {
  json assign = json::array();
  const std::size_t frames = n == 0 ? 0 : assigned.size() / n;
  for (std::size_t f = 0; f < frames; ++f) {
    for (std::size_t i = 0; i < n; ++i) {
      const int now = assigned[f * n + i];
      if (f == 0 || now != assigned[(f - 1) * n + i]) {
        assign.push_back(i), assign.push_back(f), assign.push_back(now);
      }
    }
  }
  return assign;
}

json min_sep_json(const std::vector<double>& min_sep) {
  json out = json::array();
  for (double d : min_sep) out.push_back(std::isfinite(d) ? json(std::round(d * 100.0) / 100.0) : json(nullptr));
  return out;
}

std::int64_t trail_stride(std::int64_t n, std::int64_t max_trail_uavs) {
  return n <= max_trail_uavs ? 1 : (n + max_trail_uavs - 1) / max_trail_uavs;
}

std::string render_page(const json& data, PageKind kind) {
  std::string payload = data.dump();
  std::string escaped;
  escaped.reserve(payload.size());
  for (char c : payload) {
    if (c == '<') {
      escaped += "\\u003c";
    } else {
      escaped += c;
    }
  }
  std::string page(page_template());
  const std::string marker = "@SWARM_REPLAY_DATA@";
  const std::size_t at = page.find(marker);
  if (at == std::string::npos) throw std::logic_error("replay page template has no data marker");
  page.replace(at, marker.size(), escaped);
  if (kind == PageKind::kLive) {
    const std::string csp = "default-src 'none';";
    const std::size_t c = page.find(csp);
    if (c == std::string::npos) throw std::logic_error("page template has no \"default-src 'none';\"");
    page.replace(c, csp.size(), "default-src 'none'; connect-src 'self';");
  }
  return page;
}

}  // namespace swarm::viewer
