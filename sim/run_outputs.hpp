#pragma once
// Output files of a run (formats in docs/outputs.md):
//   trajectory.csv — t,id,rx,ry,theta,v,omega,rz,vz,gamma_x,gamma_y,ref_x,ref_y,ref_z,assigned
//                    every `every`-th tick plus the last; floats in shortest round-trip form.
//   summary.json   — RunMetrics::summary() plus whatever the caller adds.
// Files are written under temporary names and renamed only by finish(), so a failed run
// leaves nothing that looks complete. Outputs of an earlier run in the same folder are
// removed when a recorder starts.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "common/run_metrics.hpp"
#include "common/scenario.hpp"

namespace swarm {

/// Shortest decimal text that parses back to exactly `v` (std::to_chars).
std::string format_double(double v);

class RunRecorder {
 public:
  /// Creates `out_dir` if needed. Throws std::runtime_error if it cannot be written.
  RunRecorder(const Scenario& scenario, std::filesystem::path out_dir, std::int64_t every);
  ~RunRecorder();  // removes temporary files unless finish() succeeded
  RunRecorder(const RunRecorder&) = delete;
  RunRecorder& operator=(const RunRecorder&) = delete;

  /// Feed every tick in order (k = 0 .. num_steps). With a `pool` the metrics and the CSV
  /// text are computed across its threads; the files are identical for every pool size.
  void record(const TickRecord& tick, WorkerPool* pool = nullptr);

  /// Writes summary.json (metrics summary merged with `extra`), then renames both files into
  /// place. Returns the summary. Throws std::runtime_error on an I/O failure.
  nlohmann::json finish(const nlohmann::json& extra = nlohmann::json::object());

  const RunMetrics& metrics() const { return metrics_; }
  const std::filesystem::path& out_dir() const { return out_dir_; }

 private:
  bool should_write(std::int64_t k) const;
  void append_line(std::string& out, std::string_view t, const UavTickRecord& r) const;
  const Scenario& scenario_;
  std::filesystem::path out_dir_;
  std::int64_t every_;
  std::int64_t last_k_;
  RunMetrics metrics_;
  std::filesystem::path csv_tmp_, csv_final_, summary_tmp_, summary_final_;
  std::ofstream csv_;
  std::vector<std::string> chunks_;  // CSV text of one tick, one per pool chunk
  bool finished_ = false;
};

}  // namespace swarm
