// --set overrides of a scenario's parameters: common/scenario_overrides.hpp.

#include "common/scenario_overrides.hpp"

#include <string_view>

#include "common/scenario_params.hpp"
#include "common/scenario_reader.hpp"

namespace swarm {

namespace {

using namespace scenario_reader;  // kSetSource, trim, describe, suggestion, join


[[noreturn]] void override_error(const ParamOverride& o, const std::string& key,
                                 const std::string& message) {
  throw ScenarioError(kSetSource, 0, key, message + " (in --set " + o.key + "=" + o.value + ")");
}

/// One YAML scalar from override text.
YAML::Node override_scalar(const ParamOverride& o, const std::string& key, std::string_view text) {
  YAML::Node n;
  try {
    n = YAML::Load(std::string(trim(text)));
  } catch (const YAML::Exception& e) {
    override_error(o, key, "cannot parse value '" + std::string(text) + "': " + e.msg);
  }
  if (n.IsNull()) override_error(o, key, "empty value");
  if (!n.IsScalar()) {
    override_error(o, key, "expected a single value, got " + describe(n));
  }
  return n;
}

/// Splits "a,b,c" or "[a, b, c]" (brackets anywhere are ignored) into YAML scalars.
std::vector<YAML::Node> override_list(const ParamOverride& o, const std::string& key) {
  std::string text;
  for (const char c : o.value) {
    if (c != '[' && c != ']') text += c;
  }
  std::vector<YAML::Node> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string_view piece =
        std::string_view(text).substr(start, comma == std::string::npos ? std::string::npos
                                                                        : comma - start);
    if (trim(piece).empty()) override_error(o, key, "empty item in comma-separated list");
    out.push_back(override_scalar(o, key, piece));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

/// The YAML value of override `o` for parameter `d` (path `path`, for errors).
YAML::Node override_value(const ParamDescriptor& d, const ParamOverride& o,
                          const std::string& path) {
  YAML::Node value;
  if (d.type == ParamType::kVector3) {
    for (const YAML::Node& item : override_list(o, path)) value.push_back(item);
  } else if (d.type == ParamType::kMatrix3) {
    const std::vector<YAML::Node> items = override_list(o, path);
    if (items.size() != 9) {
      override_error(o, path, "expected 9 comma-separated numbers (row-major), got " +
                                  std::to_string(items.size()));
    }
    for (std::size_t r = 0; r < 3; ++r) {
      YAML::Node row;
      for (std::size_t c = 0; c < 3; ++c) row.push_back(items[3 * r + c]);
      value.push_back(row);
    }
  } else {
    value = override_scalar(o, path, o.value);
  }
  return value;
}

/// Sets root.params.KEY (a dotted key is nested) to `value`, making missing or null
/// mappings on the way. False, changing nothing more, when something on the way is not a
/// mapping: the parser then reports that against the file.
bool put_param(YAML::Node& root, std::string_view key, const YAML::Node& value) {
  if (!root["params"] || root["params"].IsNull()) {
    root["params"] = YAML::Node(YAML::NodeType::Map);
  }
  YAML::Node node = root["params"];
  for (std::size_t dot = key.find('.'); dot != std::string_view::npos; dot = key.find('.')) {
    if (!node.IsMap()) return false;
    const std::string part(key.substr(0, dot));
    if (!node[part] || node[part].IsNull()) node[part] = YAML::Node(YAML::NodeType::Map);
    node.reset(node[part]);  // rebinds; assignment would overwrite the value
    key.remove_prefix(dot + 1);
  }
  if (!node.IsMap()) return false;
  node[std::string(key)] = value;
  return true;
}

}  // namespace

std::map<std::string, std::string> apply_overrides(YAML::Node& root,
                                                   const std::vector<ParamOverride>& overrides) {
  std::map<std::string, std::string> applied;
  for (const ParamOverride& o0 : overrides) {
    const ParamOverride o{std::string(trim(o0.key)), std::string(trim(o0.value))};
    std::string name = o.key;
    if (name.rfind("params.", 0) == 0) name = name.substr(7);
    const ParamDescriptor* d = find_param(name);
    if (d == nullptr) {
      const std::vector<std::string_view> known = param_override_keys();
      throw ScenarioError(kSetSource, 0, o.key,
                          "unknown parameter '" + o.key + "'" + suggestion(name, known) +
                              "; known: " + join(known));
    }
    const std::string path = "params." + name;
    if (put_param(root, name, override_value(*d, o, path))) applied[path] = o.key + "=" + o.value;
  }
  return applied;
}

ParamOverride parse_override(const std::string& assignment) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos) {
    throw ScenarioError(kSetSource, 0, std::string(trim(assignment)),
                        "expected key=value, got '" + assignment + "'");
  }
  ParamOverride o{std::string(trim(std::string_view(assignment).substr(0, eq))),
                  std::string(trim(std::string_view(assignment).substr(eq + 1)))};
  if (o.key.empty()) {
    throw ScenarioError(kSetSource, 0, "", "missing key in '" + assignment + "' (expected key=value)");
  }
  return o;
}

}  // namespace swarm
