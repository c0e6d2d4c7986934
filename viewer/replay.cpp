#include "viewer/replay.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <unordered_map>
#include <vector>

#include "common/scenario_params.hpp"
#include "viewer/page_data.hpp"

namespace swarm::viewer {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

constexpr const char* kHeader = "t,id,rx,ry,theta,v,omega,rz,vz,gamma_x,gamma_y,ref_x,ref_y,ref_z,assigned";
constexpr int kColumns = 15;

std::string line_prefix(const fs::path& file, std::int64_t line) {
  return file.string() + ":" + std::to_string(line) + ": ";
}

std::int32_t to_cm(double metres, const fs::path& file, std::int64_t line) {
  const double cm = std::round(metres * 100.0);
  if (!(std::abs(cm) < 2.0e9)) throw ReplayError(file, line, "position out of range for the page (|x| >= 2e7 m)");
  return static_cast<std::int32_t>(cm);
}

json read_summary(const fs::path& out_dir) {
  const fs::path file = out_dir / "summary.json";
  std::ifstream in(file);
  if (!in) throw ReplayError(file, 0, "cannot open (not the folder of a finished run?)");
  try {
    json s = json::parse(in);
    for (const char* key : {"scenario", "dt", "t_end", "ticks", "events"}) {
      if (!s.contains(key)) throw ReplayError(file, 0, std::string("missing key \"") + key + "\"");
    }
    return s;
  } catch (const json::exception& e) {
    throw ReplayError(file, 0, std::string("not valid JSON (truncated?): ") + e.what());
  }
}

struct Event {
  double t;
  int uav;
  std::string what;
};

// Streams trajectory.csv and keeps the decimated frames.
class TrajectoryReader {
 public:
  TrajectoryReader(const Scenario& scenario, const FramePlan& plan, std::vector<Event> events)
      : scenario_(scenario), plan_(plan), events_(std::move(events)) {
    const std::size_t n = scenario.uavs.size();
    for (std::size_t i = 0; i < n; ++i) index_[scenario.uavs[i].id] = i;
    x_.assign(n, 0.0), y_.assign(n, 0.0), z_.assign(n, 0.0), gx_.assign(n, 0.0), gy_.assign(n, 0.0);
    assigned_.assign(n, -1);
    seen_.assign(n, 0);
    ever_seen_.assign(n, 0);
    active_.assign(n, 1);
    std::sort(events_.begin(), events_.end(), [](const Event& a, const Event& b) { return a.t < b.t; });
  }

  void read(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw ReplayError(file, 0, "cannot open (not the folder of a finished run?)");
    file_ = file;
    std::string text;
    std::int64_t line = 0;
    bool ended_with_newline = true;
    while (std::getline(in, text)) {
      ++line;
      ended_with_newline = !in.eof();
      if (line == 1) {
        if (text != kHeader) throw ReplayError(file, 1, "header is not \"" + std::string(kHeader) + "\"");
        continue;
      }
      if (!ended_with_newline) throw ReplayError(file, line, "last line has no newline: the file is truncated");
      row(text, line);
    }
    if (line == 0) throw ReplayError(file, 0, "empty file (truncated?)");
    if (tick_ < 0) throw ReplayError(file, line, "no rows after the header");
    finish_tick(line);
    const std::int64_t last = scenario_.params.num_steps();
    if (tick_ != last) {
      throw ReplayError(file, line, "the last row is at tick " + std::to_string(tick_) + " but the run has " +
                                        std::to_string(last) + " ticks: the file is truncated");
    }
    if (frame_ticks_.back() != tick_) add_frame(true);
  }

  const std::vector<std::int64_t>& frame_ticks() const { return frame_ticks_; }
  const std::vector<std::int32_t>& positions() const { return pos_; }
  const std::vector<int>& assignments() const { return frame_assigned_; }
  const std::vector<double>& min_sep() const { return frame_min_; }
  std::int64_t recorded_ticks() const { return recorded_; }

 private:
  void row(const std::string& text, std::int64_t line) {
    double v[kColumns];
    const char* p = text.data();
    const char* end = p + text.size();
    for (int c = 0; c < kColumns; ++c) {
      auto [next, ec] = std::from_chars(p, end, v[c]);
      if (ec != std::errc() || (c + 1 < kColumns ? (next == end || *next != ',') : next != end)) {
        throw ReplayError(file_, line, "malformed row (column " + std::to_string(c + 1) + " of " +
                                           std::to_string(kColumns) + "; truncated?)");
      }
      p = next + 1;
    }
    if (!std::isfinite(v[0])) throw ReplayError(file_, line, "t is not a finite number");
    const std::int64_t k = std::llround(v[0] / scenario_.params.dt);
    if (k != tick_) {
      if (k < tick_) throw ReplayError(file_, line, "t goes backwards");
      if (tick_ >= 0) finish_tick(line);
      start_tick(k, line);
    }
    const auto it = index_.find(static_cast<int>(v[1]));
    if (v[1] != std::floor(v[1]) || it == index_.end()) {
      throw ReplayError(file_, line, "uav id " + format_number(v[1]) + " is not a UAV of scenario " + scenario_.name);
    }
    const std::size_t i = it->second;
    if (seen_[i]) throw ReplayError(file_, line, "uav " + std::to_string(scenario_.uavs[i].id) + " twice at one tick");
    seen_[i] = ever_seen_[i] = 1;
    x_[i] = v[2], y_[i] = v[3], z_[i] = v[7], gx_[i] = v[9], gy_[i] = v[10];
    assigned_[i] = static_cast<int>(v[14]);
  }

  static std::string format_number(double v) { return shortest_number(v); }

  void start_tick(std::int64_t k, std::int64_t line) {
    if (k > scenario_.params.num_steps()) {
      throw ReplayError(file_, line, "tick " + std::to_string(k) + " is after the run's last tick " +
                                         std::to_string(scenario_.params.num_steps()));
    }
    tick_ = k;
    std::fill(seen_.begin(), seen_.end(), 0);
    const double t = static_cast<double>(k) * scenario_.params.dt;
    for (; next_event_ < events_.size() && events_[next_event_].t <= t + 1e-9; ++next_event_) {
      const auto it = index_.find(events_[next_event_].uav);
      if (it != index_.end()) active_[it->second] = events_[next_event_].what == "rejoined" ? 1 : 0;
    }
  }

  void finish_tick(std::int64_t line) {
    for (std::size_t i = 0; i < seen_.size(); ++i) {
      if (!ever_seen_[i]) {
        throw ReplayError(file_, line, "uav " + std::to_string(scenario_.uavs[i].id) + " has no row at t = " +
                                           shortest_number(static_cast<double>(tick_) * scenario_.params.dt));
      }
    }
    ++recorded_;
    const double sep = min_separation(x_, y_, z_, active_, order_);
    const std::int64_t window = tick_ / plan_.window;
    if (frame_ticks_.empty() || window != last_window_) {
      last_window_ = window;
      add_frame(false);
      frame_min_.back() = sep;
    } else {
      frame_min_.back() = std::min(frame_min_.back(), sep);
    }
  }

  void add_frame(bool own_min) {
    frame_ticks_.push_back(tick_);
    for (std::size_t i = 0; i < x_.size(); ++i) {
      for (double m : {x_[i], y_[i], z_[i], gx_[i], gy_[i]}) pos_.push_back(to_cm(m, file_, 0));
      frame_assigned_.push_back(assigned_[i]);
    }
    frame_min_.push_back(own_min ? min_separation(x_, y_, z_, active_, order_)
                                 : std::numeric_limits<double>::infinity());
  }

  const Scenario& scenario_;
  FramePlan plan_;
  std::vector<Event> events_;
  std::size_t next_event_ = 0;
  fs::path file_;
  std::unordered_map<int, std::size_t> index_;
  std::vector<double> x_, y_, z_, gx_, gy_;
  std::vector<int> assigned_;
  std::vector<char> seen_, ever_seen_, active_;
  std::vector<std::size_t> order_;
  std::int64_t tick_ = -1, last_window_ = -1, recorded_ = 0;
  std::vector<std::int64_t> frame_ticks_;
  std::vector<std::int32_t> pos_;
  std::vector<int> frame_assigned_;
  std::vector<double> frame_min_;
};

void check_summary_matches(const json& s, const Scenario& scenario, const fs::path& file) {
  const auto& p = scenario.params;
  try {
    const bool same = s.at("scenario").get<std::string>() == scenario.name &&
                      std::abs(s.at("dt").get<double>() - p.dt) <= 1e-12 * p.dt &&
                      std::abs(s.at("t_end").get<double>() - p.t_end) <= 1e-9 * p.t_end &&
                      s.at("ticks").get<std::int64_t>() == p.num_steps() + 1;
    if (!same) {
      throw ReplayError(file, 0, "the run (scenario " + s.at("scenario").dump() + ", dt " + s.at("dt").dump() +
                                     ", t_end " + s.at("t_end").dump() + ", ticks " + s.at("ticks").dump() +
                                     ") is not scenario " + scenario.name + " (" + scenario.source +
                                     "); name the scenario the run flew (swarm view --scenario FILE --set ...)");
    }
  } catch (const json::exception& e) {
    throw ReplayError(file, 0, std::string("malformed: ") + e.what());
  }
}

std::vector<Event> read_events(const json& s, const fs::path& file) {
  std::vector<Event> out;
  try {
    for (const json& e : s.at("events")) {
      out.push_back({e.at("t").get<double>(), e.at("uav").get<int>(), e.at("event").get<std::string>()});
    }
  } catch (const json::exception& e) {
    throw ReplayError(file, 0, std::string("malformed \"events\": ") + e.what());
  }
  return out;
}

}  // namespace

ReplayError::ReplayError(const fs::path& file, std::int64_t line, const std::string& message)
    : std::runtime_error(line_prefix(file, line) + message) {}

FramePlan plan_frames(std::int64_t num_steps, std::int64_t uavs, const ReplayOptions& options) {
  const std::int64_t ticks = num_steps + 1;
  const std::int64_t by_cells = std::max<std::int64_t>(2, options.max_cells / std::max<std::int64_t>(1, uavs));
  FramePlan plan;
  plan.frames = std::max<std::int64_t>(2, std::min(options.max_frames, by_cells));
  plan.window = std::max<std::int64_t>(1, (ticks + plan.frames - 1) / plan.frames);
  return plan;
}

json build_replay_data(const fs::path& out_dir, const Scenario& scenario, const ReplayOptions& options) {
  if (!fs::is_directory(out_dir)) throw ReplayError(out_dir, 0, "no such run folder");
  const fs::path summary_file = out_dir / "summary.json";
  const json summary = read_summary(out_dir);
  check_summary_matches(summary, scenario, summary_file);
  const std::vector<Event> events = read_events(summary, summary_file);
  const auto n = static_cast<std::int64_t>(scenario.uavs.size());
  const FramePlan plan = plan_frames(scenario.params.num_steps(), n, options);

  TrajectoryReader reader(scenario, plan, events);
  reader.read(out_dir / "trajectory.csv");
  const auto& ticks = reader.frame_ticks();
  const double dt = scenario.params.dt;

  // Targets (and, last, the centroid) at every frame [cm].
  std::vector<std::int32_t> targets;
  for (std::int64_t k : ticks) append_target_positions(scenario, static_cast<double>(k) * dt, targets);
  json event_list = json::array();
  for (const Event& e : events) event_list.push_back({{"t", e.t}, {"uav", e.uav}, {"event", e.what}});
  json frame_ticks = json::array();
  for (std::int64_t k : ticks) frame_ticks.push_back(k);
  const std::int64_t stride = trail_stride(n, options.max_trail_uavs);

  json summary_view = json::object();
  for (const char* key : {"status", "mode", "min_pair_distance", "collision", "collision_radius", "collision_pairs"}) {
    if (summary.contains(key)) summary_view[key] = summary[key];
  }
  json data = scenario_page_data(scenario);
  data.update(json{
      {"format", 1},
      {"summary", summary_view},
      {"frame_ticks", frame_ticks},
      {"positions", base64_int32(reader.positions())},
      {"target_positions", base64_int32(targets)},
      {"assign", assignment_changes(reader.assignments(), scenario.uavs.size())},
      {"min_sep", min_sep_json(reader.min_sep())},
      {"events", event_list},
      {"decimation",
       {{"frames", ticks.size()},
        {"window_ticks", plan.window},
        {"recorded_ticks", reader.recorded_ticks()},
        {"ticks", scenario.params.num_steps() + 1},
        {"trail_stride", stride},
        {"rule", "one frame per window of " + std::to_string(plan.window) +
                     " ticks (its first recorded tick) plus the last tick; minimum separation = "
                     "minimum over every recorded tick of the window; positions in cm; trails for every " +
                     std::to_string(stride) + (stride == 1 ? "st" : "th") + " UAV"}}},
  });
  return data;
}

std::string render_replay_html(const json& data) { return render_page(data, PageKind::kReplay); }

fs::path write_replay(const fs::path& out_dir, const Scenario& scenario, const ReplayOptions& options) {
  const std::string page = render_replay_html(build_replay_data(out_dir, scenario, options));
  const fs::path final_path = out_dir / "replay.html";
  const fs::path tmp = out_dir / "replay.html.partial";
  {
    std::ofstream out(tmp, std::ios::out | std::ios::trunc | std::ios::binary);
    out << page;
    out.flush();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw std::runtime_error("write failed: " + tmp.string());
    }
  }
  fs::rename(tmp, final_path);
  return final_path;
}

Scenario scenario_of_run(const fs::path& out_dir, const std::string& scenario_arg,
                         const std::vector<ParamOverride>& overrides) {
  if (!fs::is_directory(out_dir)) throw ReplayError(out_dir, 0, "no such run folder");
  if (!scenario_arg.empty()) return load_scenario(scenario_arg, overrides);
  const json summary = read_summary(out_dir);
  const fs::path file = out_dir / "summary.json";
  if (!summary.at("scenario").is_string()) throw ReplayError(file, 0, "\"scenario\" is not a string");
  const std::string name = summary.at("scenario").get<std::string>();
  if (!builtin_scenario_text(name)) {
    throw ReplayError(file, 0, "scenario \"" + name +
                                   "\" is not a builtin scenario; name the file it was run from "
                                   "(swarm view DIR --scenario FILE [--set ...])");
  }
  return load_scenario("builtin:" + name, overrides);
}

}  // namespace swarm::viewer
