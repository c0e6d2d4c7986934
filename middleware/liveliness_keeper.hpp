#pragma once
// Keeps MANUAL_BY_TOPIC writers alive while their process lives but does not write: asserts
// the liveliness of every writer that stayed silent for a period, from its own thread.
// Writers that wrote (note_write) within the period are skipped, so a run whose writers write
// more often than that costs no liveliness traffic. Shared by swarm-sim and the agents.

#include <cstdint>
#include <memory>

#include <fastdds/dds/publisher/DataWriter.hpp>

#include "middleware/qos_sizing.hpp"

namespace swarm::middleware {

/// Thread-safe. remove() a writer (or destroy the keeper) BEFORE deleting the writer.
class LivelinessKeeper {
 public:
  /// Asserts writers silent for `period_s` [s] (finite, > 0; use lease x
  /// kLivelinessPeriodFraction). Throws std::invalid_argument otherwise.
  explicit LivelinessKeeper(double period_s = kLivelinessAnnouncementS);
  ~LivelinessKeeper();
  LivelinessKeeper(const LivelinessKeeper&) = delete;
  LivelinessKeeper& operator=(const LivelinessKeeper&) = delete;

  /// Starts keeping `writer` (null is ignored); its first assertion is immediate.
  void add(eprosima::fastdds::dds::DataWriter* writer);
  void remove(eprosima::fastdds::dds::DataWriter* writer);
  /// Optional: tell the keeper `writer` just wrote (the write asserted liveliness).
  void note_write(eprosima::fastdds::dds::DataWriter* writer);
  /// Explicit assertions sent so far (for tests / measurements).
  std::uint64_t assertions() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swarm::middleware
