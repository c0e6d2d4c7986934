#pragma once
// swarm-sim's Telemetry writer (topic swarm/telemetry, idl/swarm_msgs.idl; docs/viewer.md
// "Live view"): the whole swarm for monitors such as `swarm watch`.
//
// Decimation is on WALL time: a tick is written when a monitor is matched and it is tick 0,
// the run's last tick, or the first tick at least kTelemetryPeriodS after the previous write.
// So a monitor gets <= 10 samples/s (+ the last tick) however fast the run goes, and with no
// monitor nothing is built or written. The writer is best effort, volatile, KEEP_LAST 1 (the
// topic table) and ASYNCHRONOUS (write() copies the sample and returns; Fast DDS's own
// thread sends it, fragmented if large): a slow, stopped or vanished monitor never holds up
// the tick loop, and one that joins mid-run gets the next sample.

#include <chrono>
#include <cstdint>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <vector>

#include "common/run_metrics.hpp"
#include "common/scenario.hpp"
#include "middleware/qos_sizing.hpp"

namespace swarm::middleware {

inline constexpr double kTelemetryPeriodS = 0.1;  ///< [s] of wall time between samples, at least

class TelemetryWriter {
 public:
  /// Creates the topic, a publisher of its own and the writer on `participant` (which must
  /// outlive this object; the writer is deleted with it). Throws std::runtime_error.
  TelemetryWriter(eprosima::fastdds::dds::DomainParticipant& participant, const Scenario& scenario,
                  std::uint64_t run_id, RunMode mode);
  ~TelemetryWriter();
  TelemetryWriter(const TelemetryWriter&) = delete;
  TelemetryWriter& operator=(const TelemetryWriter&) = delete;

  /// Writes `record` (tick record.k, every UAV; target indices as in the record) if the rule
  /// above says so; `last_tick` forces it (when a monitor is matched). Returns whether it wrote.
  bool offer(const TickRecord& record, bool last_tick);

  std::uint64_t samples_written() const { return written_; }

 private:
  eprosima::fastdds::dds::DomainParticipant& participant_;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  std::uint64_t run_id_;
  std::int64_t num_ticks_;
  std::chrono::steady_clock::time_point last_write_{};
  bool any_written_ = false;
  std::uint64_t written_ = 0;
};

}  // namespace swarm::middleware
