#include "sim/run_outputs.hpp"

#include <charconv>
#include <stdexcept>
#include <system_error>

namespace swarm {

std::string format_double(double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

RunRecorder::RunRecorder(const Scenario& scenario, std::filesystem::path out_dir,
                         std::int64_t every)
    : scenario_(scenario),
      out_dir_(std::move(out_dir)),
      every_(every),
      last_k_(scenario.params.num_steps()),
      metrics_(scenario) {
  if (every_ < 1) throw std::invalid_argument("--every must be >= 1");
  std::error_code ec;
  std::filesystem::create_directories(out_dir_, ec);
  if (ec) {
    throw std::runtime_error("cannot create output folder " + out_dir_.string() + ": " +
                             ec.message());
  }
  csv_final_ = out_dir_ / "trajectory.csv";
  summary_final_ = out_dir_ / "summary.json";
  csv_tmp_ = out_dir_ / "trajectory.csv.partial";
  summary_tmp_ = out_dir_ / "summary.json.partial";
  // Outputs of an earlier run must not be mistaken for this run's.
  std::filesystem::remove(csv_final_, ec);
  std::filesystem::remove(summary_final_, ec);
  std::filesystem::remove(out_dir_ / "replay.html", ec);  // `swarm run`'s page (docs/viewer.md)
  csv_.open(csv_tmp_, std::ios::out | std::ios::trunc);
  if (!csv_) throw std::runtime_error("cannot write " + csv_tmp_.string());
  csv_ << "t,id,rx,ry,theta,v,omega,rz,vz,gamma_x,gamma_y,ref_x,ref_y,ref_z,assigned\n";
}

RunRecorder::~RunRecorder() {
  if (finished_) return;
  csv_.close();
  std::error_code ec;
  std::filesystem::remove(csv_tmp_, ec);
  std::filesystem::remove(summary_tmp_, ec);
}

bool RunRecorder::should_write(std::int64_t k) const { return k % every_ == 0 || k == last_k_; }

namespace {

void append_double(std::string& out, double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, res.ptr);
}

void append_int(std::string& out, int v) {
  char buf[16];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);  // std::to_string's text
  out.append(buf, res.ptr);
}

}  // namespace

void RunRecorder::append_line(std::string& out, std::string_view t, const UavTickRecord& r) const {
  out += t;
  out += ',';
  append_int(out, r.id);
  for (int i = 0; i < 7; ++i) {
    out += ',';
    append_double(out, r.x[i]);
  }
  for (double v : {r.gamma.x(), r.gamma.y(), r.ref.x(), r.ref.y(), r.ref.z()}) {
    out += ',';
    append_double(out, v);
  }
  out += ',';
  append_int(out, r.target_index == kCentroid
                      ? -1
                      : scenario_.targets.at(static_cast<std::size_t>(r.target_index)).id);
  out += '\n';
}

void RunRecorder::record(const TickRecord& tick, WorkerPool* pool) {
  const bool write = should_write(tick.k);
  metrics_.observe(tick, write, pool);
  if (!write) return;
  const std::string t = format_double(tick.t);
  chunks_.resize(static_cast<std::size_t>(pool != nullptr ? pool->size() : 1));
  for_chunks(pool, tick.uavs.size(), [&](std::size_t begin, std::size_t end, int chunk) {
    std::string& out = chunks_[static_cast<std::size_t>(chunk)];
    out.clear();
    for (std::size_t i = begin; i < end; ++i) append_line(out, t, tick.uavs[i]);
  });
  for (std::string& out : chunks_) {  // chunk order = UAV order
    csv_.write(out.data(), static_cast<std::streamsize>(out.size()));
    out.clear();
  }
}

nlohmann::json RunRecorder::finish(const nlohmann::json& extra) {
  nlohmann::json summary = metrics_.summary();
  for (const auto& [key, value] : extra.items()) summary[key] = value;
  csv_.flush();
  if (!csv_) throw std::runtime_error("write failed: " + csv_tmp_.string());
  csv_.close();
  {
    std::ofstream out(summary_tmp_, std::ios::out | std::ios::trunc);
    out << summary.dump(2) << '\n';
    out.flush();
    if (!out) throw std::runtime_error("write failed: " + summary_tmp_.string());
  }
  std::filesystem::rename(csv_tmp_, csv_final_);
  std::filesystem::rename(summary_tmp_, summary_final_);
  finished_ = true;
  return summary;
}

}  // namespace swarm
