// The scenario loader's reading of a YAML tree: common/scenario_reader.hpp.

#include "common/scenario_reader.hpp"

#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>
#include <system_error>

namespace swarm::scenario_reader {

std::string_view trim(std::string_view s) {
  const auto is_space = [](char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n';
  };
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

std::string join(std::span<const std::string_view> items, std::string_view sep) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += sep;
    out += items[i];
  }
  return out;
}

namespace {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      const char ca = static_cast<char>(std::tolower(static_cast<unsigned char>(a[i - 1])));
      const char cb = static_cast<char>(std::tolower(static_cast<unsigned char>(b[j - 1])));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (ca == cb ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string suggestion(std::string_view name, std::span<const std::string_view> known) {
  std::string_view best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const auto k : known) {
    const std::size_t d = edit_distance(name, k);
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  if (best.empty() || best_d > std::max<std::size_t>(1, std::min(name.size(), best.size()) / 3)) {
    return "";
  }
  return " (did you mean '" + std::string(best) + "'?)";
}

namespace {

// Where documents start: the mark of each document's first node (of its start, when empty).
class DocumentMarks : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> starts;
  void OnDocumentStart(const YAML::Mark& mark) override {
    starts.push_back(mark);
    first_node_seen_ = false;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { node(m); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { node(m); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                const std::string&) override {
    node(m);
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    node(m);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    node(m);
  }
  void OnMapEnd() override {}

 private:
  void node(const YAML::Mark& m) {
    if (!first_node_seen_ && !starts.empty()) starts.back() = m;
    first_node_seen_ = true;
  }
  bool first_node_seen_ = false;
};

}  // namespace

// Not YAML::LoadAll: on some malformed text (e.g. "{}, a") yaml-cpp 0.7 returns an empty
// document again and again without consuming input, and LoadAll never returns (its memory
// grows without bound). A scenario holds one document, so at most two are looked at.
int second_document_line(const std::string& text) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentMarks marks;
  while (marks.starts.size() < 2 && parser.HandleNextDocument(marks)) {
  }
  if (marks.starts.size() < 2) return 0;
  const YAML::Mark& m = marks.starts[1];
  return m.is_null() ? 1 : m.line + 1;
}

int mark_line(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.is_null() ? 0 : m.line + 1;
}

std::string child_path(const std::string& parent, std::string_view key) {
  return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

std::string index_path(const std::string& parent, std::size_t i) {
  return parent + "[" + std::to_string(i) + "]";
}

std::string describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Undefined:
    case YAML::NodeType::Null: return "nothing (null)";
    case YAML::NodeType::Sequence: return "a sequence";
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Scalar:
      if (n.Tag() == "!") return "the string \"" + n.Scalar() + "\"";
      return "'" + n.Scalar() + "'";
  }
  return "something else";
}

const std::string* Context::override_for(const std::string& path) const {
  for (const auto& [key, text] : overridden_) {
    if (path.size() >= key.size() && path.compare(0, key.size(), key) == 0 &&
        (path.size() == key.size() || path[key.size()] == '.' || path[key.size()] == '[')) {
      return &text;
    }
  }
  return nullptr;
}

void Context::fail(const Field& f, const std::string& message) const {
  if (const std::string* text = override_for(f.path)) {
    throw ScenarioError(kSetSource, 0, f.path,
                        message + " (from --set " + *text + ", applied to " + source_ + ")");
  }
  throw ScenarioError(source_, f.line, f.path, message);
}

double Context::number(const Field& f) const {
  const YAML::Node& n = f.node;
  if (!n.IsScalar()) fail(f, "expected a number, got " + describe(n));
  const std::string& s = n.Scalar();
  const std::string& tag = n.Tag();
  if (tag != "?" && tag != "tag:yaml.org,2002:float" && tag != "tag:yaml.org,2002:int") {
    fail(f, "expected a number, got " + describe(n));
  }
  std::string_view body = s;
  bool negative = false;
  if (!body.empty() && (body.front() == '+' || body.front() == '-')) {
    negative = body.front() == '-';
    body.remove_prefix(1);
  }
  std::string lower(body);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (lower == ".inf" || lower == "inf" || lower == "infinity" || lower == ".nan" ||
      lower == "nan") {
    fail(f, "must be a finite number, got " + s);
  }
  const bool starts_ok =
      !body.empty() && (std::isdigit(static_cast<unsigned char>(body.front())) ||
                        (body.front() == '.' && body.size() > 1 &&
                         std::isdigit(static_cast<unsigned char>(body[1]))));
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(body.data(), body.data() + body.size(), v);
  if (starts_ok && ec == std::errc::result_out_of_range &&
      ptr == body.data() + body.size()) {
    fail(f, "must be a finite number, got " + s + " (out of the range of a double)");
  }
  if (!starts_ok || ec != std::errc() || ptr != body.data() + body.size()) {
    fail(f, "expected a number, got " + describe(n));
  }
  if (negative) v = -v;
  if (!std::isfinite(v)) fail(f, "must be a finite number, got " + s);
  return v;
}

int Context::integer(const Field& f) const {
  const YAML::Node& n = f.node;
  if (!n.IsScalar() || (n.Tag() != "?" && n.Tag() != "tag:yaml.org,2002:int")) {
    fail(f, "expected an integer, got " + describe(n));
  }
  std::string_view body = n.Scalar();
  if (!body.empty() && body.front() == '+') body.remove_prefix(1);
  long long v = 0;
  const auto [ptr, ec] = std::from_chars(body.data(), body.data() + body.size(), v, 10);
  const bool whole = !body.empty() && ptr == body.data() + body.size();
  if (whole && (ec == std::errc::result_out_of_range || v < std::numeric_limits<int>::min() ||
                v > std::numeric_limits<int>::max())) {
    fail(f, "must be an integer in [" + std::to_string(std::numeric_limits<int>::min()) + ", " +
                std::to_string(std::numeric_limits<int>::max()) + "], got " + n.Scalar());
  }
  if (ec != std::errc() || !whole) {
    fail(f, "expected an integer, got " + describe(n));
  }
  return static_cast<int>(v);
}

std::string Context::string(const Field& f) const {
  if (!f.node.IsScalar()) fail(f, "expected a string, got " + describe(f.node));
  return f.node.Scalar();
}

std::size_t Context::choice(const Field& f, std::span<const std::string_view> names) const {
  if (f.node.IsScalar()) {
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (f.node.Scalar() == names[i]) return i;
    }
  }
  std::string msg = "must be one of " + join(names) + "; got " + describe(f.node);
  if (f.node.IsScalar()) msg += suggestion(f.node.Scalar(), names);
  fail(f, msg);
}

MapReader::MapReader(const Context& ctx, const Field& self,
                     std::span<const std::string_view> allowed, std::string_view what)
    : ctx_(ctx), self_(self) {
  if (!self.node.IsMap()) {
    ctx.fail(self, "expected a mapping" + std::string(what.empty() ? "" : " of ") +
                       std::string(what) + ", got " + describe(self.node));
  }
  for (auto it = self.node.begin(); it != self.node.end(); ++it) {
    const YAML::Node key = it->first;
    const YAML::Node value = it->second;
    const int key_line = mark_line(key) > 0 ? mark_line(key) : self.line;
    if (!key.IsScalar()) {
      ctx.fail(Field{key, self.path, key_line}, "keys must be names, got " + describe(key));
    }
    const std::string name = key.Scalar();
    Field child{value, child_path(self.path, name),
                (value.IsNull() || mark_line(value) == 0) ? key_line : mark_line(value)};
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
      ctx.fail(Field{key, child.path, key_line},
               "unknown key '" + name + "'" + suggestion(name, allowed) +
                   "; allowed here: " + join(allowed));
    }
    for (const auto& [seen, field] : entries_) {
      if (seen == name) {
        ctx.fail(Field{key, child.path, key_line},
                 "duplicate key '" + name + "' (first given on line " +
                     std::to_string(field.line) + ")");
      }
    }
    entries_.emplace_back(name, std::move(child));
  }
}

std::optional<Field> MapReader::get(std::string_view key) const {
  for (const auto& [name, field] : entries_) {
    if (name == key) return field;
  }
  return std::nullopt;
}

Field MapReader::require(std::string_view key) const {
  if (auto f = get(key)) return *f;
  ctx_.fail(Field{YAML::Node(), child_path(self_.path, key), self_.line},
            "missing required key '" + std::string(key) + "'");
}

Field element(const Field& seq, std::size_t i) {
  const YAML::Node n = seq.node[i];
  const int line = mark_line(n);
  return Field{n, index_path(seq.path, i), (n.IsNull() || line == 0) ? seq.line : line};
}

}  // namespace swarm::scenario_reader
