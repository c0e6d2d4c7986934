#pragma once
// The scenario loader's reading of a YAML tree (internal to common/scenario*.cpp): a value
// with its key path and line (Field), typed reads that fail with a ScenarioError naming the
// file, line and key — or the --set assignment a value came from (Context), and mappings
// whose keys are checked against an allowed list (MapReader).

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/scenario.hpp"

namespace swarm::scenario_reader {

/// ScenarioError's file for an error in a --set assignment itself.
inline constexpr const char* kSetSource = "--set";

std::string_view trim(std::string_view s);
std::string join(std::span<const std::string_view> items, std::string_view sep = ", ");
/// " (did you mean 'x'?)" for a near miss among `known`, else "".
std::string suggestion(std::string_view name, std::span<const std::string_view> known);

/// The line (1-based) where a second YAML document of `text` starts, 0 if there is none.
int second_document_line(const std::string& text);
/// The 1-based line of `n`, 0 when it has none.
int mark_line(const YAML::Node& n);
std::string child_path(const std::string& parent, std::string_view key);
std::string index_path(const std::string& parent, std::size_t i);

/// A value in the tree, with its key path and the 1-based line to blame.
struct Field {
  YAML::Node node;
  std::string path;
  int line = 0;
};

/// What `n` is, for an error message ("a mapping", "'abc'", ...).
std::string describe(const YAML::Node& n);

/// Element i of the sequence `seq`, blamed on its own line (else the sequence's).
Field element(const Field& seq, std::size_t i);

/// The source being read and the --set assignments applied to it; every read either returns
/// a checked value or throws ScenarioError through fail().
class Context {
 public:
  Context(std::string source, std::map<std::string, std::string> overridden)
      : source_(std::move(source)), overridden_(std::move(overridden)) {}

  const std::string& source() const { return source_; }

  /// The --set assignment that produced `path` (or one of its parents), if any.
  const std::string* override_for(const std::string& path) const;
  bool overridden(const Field& f) const { return override_for(f.path) != nullptr; }

  [[noreturn]] void fail(const Field& f, const std::string& message) const;

  double number(const Field& f) const;       ///< a finite YAML int or float
  int integer(const Field& f) const;         ///< a YAML int within int's range
  std::string string(const Field& f) const;  ///< any scalar

  /// The index in `names` of the scalar `f`; anything else fails, listing the names.
  std::size_t choice(const Field& f, std::span<const std::string_view> names) const;

  template <typename E>
  E enumeration(const Field& f, std::span<const std::pair<std::string_view, E>> values) const {
    std::vector<std::string_view> names;
    for (const auto& [name, value] : values) names.push_back(name);
    return values[choice(f, names)].second;
  }

 private:
  std::string source_;
  std::map<std::string, std::string> overridden_;  ///< key path -> "key=value" text
};

/// A mapping whose keys are checked against an allowed list (unknown keys, non-scalar keys
/// and duplicate keys are errors), with lookup by key.
class MapReader {
 public:
  MapReader(const Context& ctx, const Field& self, std::span<const std::string_view> allowed,
            std::string_view what = "");

  std::optional<Field> get(std::string_view key) const;
  Field require(std::string_view key) const;

  const Field& self() const { return self_; }
  const std::vector<std::pair<std::string, Field>>& entries() const { return entries_; }

 private:
  const Context& ctx_;
  Field self_;
  std::vector<std::pair<std::string, Field>> entries_;
};

}  // namespace swarm::scenario_reader
