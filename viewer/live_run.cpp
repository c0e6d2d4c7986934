#include "viewer/live_run.hpp"

#include <cmath>
#include <limits>
#include <utility>

#include "viewer/page_data.hpp"

namespace swarm::viewer {

using nlohmann::json;

namespace {

std::int32_t cm(double metres) {
  const double v = std::round(metres * 100.0);
  if (!(std::abs(v) < 2.0e9)) return v > 0 ? 2'000'000'000 : -2'000'000'000;  // NaN -> -2e9
  return static_cast<std::int32_t>(v);
}

std::string hex(std::uint64_t v) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 15; i >= 0; --i, v >>= 4) s[static_cast<std::size_t>(i)] = kDigits[v & 15];
  return s;
}

}  // namespace

const char* to_string(LivePhase phase) {
  switch (phase) {
    case LivePhase::kGathering: return "gathering";
    case LivePhase::kRunning: return "running";
    case LivePhase::kFinished: return "finished";
    case LivePhase::kSimGone: return "sim_gone";
  }
  return "unknown";
}

LiveRun::LiveRun(Scenario scenario, std::uint64_t run_id, std::string mode, int domain,
                 const ReplayOptions& options)
    : scenario_(std::move(scenario)), run_id_(run_id), mode_(std::move(mode)), domain_(domain),
      options_(options),
      max_frames_(static_cast<std::size_t>(
          plan_frames(scenario_.params.num_steps(), static_cast<std::int64_t>(scenario_.uavs.size()), options)
              .frames)),
      last_status_(scenario_.uavs.size(), VehicleStatus::kActive),
      last_failsafe_(scenario_.uavs.size(), 0) {}

LiveRun::Frame LiveRun::make_frame(const LiveSample& sample) {
  Frame f;
  f.tick = sample.tick;
  const std::size_t n = sample.uavs.size();
  f.positions.reserve(n * kValuesPerUav);
  f.assigned.reserve(n);
  std::vector<double> x(n), y(n), z(n);
  std::vector<char> active(n);
  for (std::size_t i = 0; i < n; ++i) {
    const LiveUav& u = sample.uavs[i];
    for (double m : {u.x, u.y, u.z, u.gamma_x, u.gamma_y}) f.positions.push_back(cm(m));
    f.assigned.push_back(target_id_of_index(scenario_, u.target_index));
    x[i] = u.x, y[i] = u.y, z[i] = u.z;
    active[i] = u.status == VehicleStatus::kActive ? 1 : 0;
  }
  f.min_sep = min_separation(x, y, z, active, order_);
  append_target_positions(scenario_, static_cast<double>(sample.tick) * scenario_.params.dt, f.targets);
  return f;
}

void LiveRun::note_events(const LiveSample& sample) {
  const double t = static_cast<double>(sample.tick) * scenario_.params.dt;
  const bool first = samples_ == 0;
  for (std::size_t i = 0; i < sample.uavs.size(); ++i) {
    const LiveUav& u = sample.uavs[i];
    if (u.status != last_status_[i] || (first && u.status != VehicleStatus::kActive)) {
      events_.push_back({{"t", t}, {"uav", u.id},
                         {"event", u.status == VehicleStatus::kActive ? "rejoined" : to_string(u.status)}});
      last_status_[i] = u.status;
    }
    if (static_cast<char>(u.failsafe) != last_failsafe_[i]) {
      events_.push_back({{"t", t}, {"uav", u.id}, {"event", u.failsafe ? "failsafe_entered" : "failsafe_left"}});
      last_failsafe_[i] = u.failsafe;
    }
  }
}

bool LiveRun::add(const LiveSample& sample) {
  if (sample.run_id != run_id_ || sample.tick < 0 || sample.tick > scenario_.params.num_steps()) return false;
  if (sample.uavs.size() != scenario_.uavs.size()) return false;
  for (std::size_t i = 0; i < sample.uavs.size(); ++i) {
    if (sample.uavs[i].id != scenario_.uavs[i].id) return false;
  }
  std::lock_guard lock(m_);
  if (sample.tick <= newest_tick_) return false;
  Frame f = make_frame(sample);
  note_events(sample);
  f.seq = next_seq_++;
  if (frames_.size() >= max_frames_) {  // drop every second frame, keep the first
    std::vector<Frame> kept;
    kept.reserve(max_frames_);
    for (std::size_t i = 0; i < frames_.size(); i += 2) kept.push_back(std::move(frames_[i]));
    frames_ = std::move(kept);
  }
  frames_.push_back(std::move(f));
  newest_tick_ = sample.tick;
  ++samples_;
  if (phase_ == LivePhase::kGathering) phase_ = LivePhase::kRunning;
  return true;
}

void LiveRun::set_phase(LivePhase phase) {
  std::lock_guard lock(m_);
  if (phase_ == LivePhase::kFinished && phase == LivePhase::kSimGone) return;
  if (phase_ == LivePhase::kSimGone && phase != LivePhase::kFinished) return;
  phase_ = phase;
}

json LiveRun::frames_json(std::int64_t after_seq) const {
  json ticks = json::array(), seqs = json::array();
  std::vector<std::int32_t> positions, targets;
  std::vector<int> assigned;
  std::vector<double> min_sep;
  for (const Frame& f : frames_) {
    if (f.seq <= after_seq) continue;
    ticks.push_back(f.tick);
    seqs.push_back(f.seq);
    positions.insert(positions.end(), f.positions.begin(), f.positions.end());
    targets.insert(targets.end(), f.targets.begin(), f.targets.end());
    assigned.insert(assigned.end(), f.assigned.begin(), f.assigned.end());
    min_sep.push_back(f.min_sep);
  }
  return {{"frame_ticks", ticks},
          {"seqs", seqs},
          {"positions", base64_int32(positions)},
          {"target_positions", base64_int32(targets)},
          {"assign", assignment_changes(assigned, scenario_.uavs.size())},
          {"min_sep", min_sep_json(min_sep)}};
}

json LiveRun::status_json() const {
  return {{"run_id", hex(run_id_)},
          {"phase", to_string(phase_)},
          {"tick", newest_tick_},
          {"ticks", scenario_.params.num_steps() + 1},
          {"samples", samples_},
          {"seq", frames_.empty() ? 0 : frames_.back().seq},
          {"events_total", events_.size()},
          {"domain", domain_},
          {"mode", mode_},
          {"max_frames", max_frames_}};
}

std::string LiveRun::page() const {
  std::lock_guard lock(m_);
  json data = scenario_page_data(scenario_);
  data.update(frames_json(0));
  const auto n = static_cast<std::int64_t>(scenario_.uavs.size());
  const std::int64_t stride = trail_stride(n, options_.max_trail_uavs);
  data.update(json{
      {"format", 1},
      {"summary", {{"status", "live"}, {"mode", mode_}}},
      {"events", events_},
      {"live", status_json()},
      {"decimation",
       {{"frames", frames_.size()},
        {"recorded_ticks", samples_},
        {"ticks", scenario_.params.num_steps() + 1},
        {"trail_stride", stride},
        {"rule", "live: one frame per telemetry sample (at most 10 per second of wall time, and the last tick); "
                 "at most " + std::to_string(max_frames_) + " frames kept (every second one dropped when full); "
                 "minimum separation at the sampled ticks only; positions in cm; trails for every " +
                     std::to_string(stride) + (stride == 1 ? "st" : "th") + " UAV"}}},
  });
  return render_page(data, PageKind::kLive);
}

std::string LiveRun::poll_json(std::int64_t after_seq, std::int64_t after_events) const {
  std::lock_guard lock(m_);
  json events = json::array();
  for (std::size_t i = static_cast<std::size_t>(std::max<std::int64_t>(0, after_events)); i < events_.size(); ++i) {
    events.push_back(events_[i]);
  }
  json out = {{"status", status_json()}, {"frames", frames_json(after_seq)}, {"events", events}};
  return out.dump();
}

std::int64_t LiveRun::samples() const {
  std::lock_guard lock(m_);
  return samples_;
}
std::int64_t LiveRun::newest_tick() const {
  std::lock_guard lock(m_);
  return newest_tick_;
}
std::size_t LiveRun::frames_held() const {
  std::lock_guard lock(m_);
  return frames_.size();
}
LivePhase LiveRun::phase() const {
  std::lock_guard lock(m_);
  return phase_;
}

}  // namespace swarm::viewer
