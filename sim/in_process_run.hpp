#pragma once
// The single-process simulator: the plant, the swarm guidance and the recorder in one loop.

#include <atomic>
#include <cstdint>
#include <functional>

#include "sim/plant.hpp"
#include "sim/run_outputs.hpp"
#include "sim/swarm_guidance.hpp"

namespace swarm {

struct RunProgress {
  std::int64_t k = 0;      ///< ticks done
  std::int64_t total = 0;  ///< num_steps + 1 ticks in all
  double t = 0.0;          ///< [s]
};

/// Runs ticks k = 0 .. num_steps: decide from the states of tick k, record, and (but for the
/// last tick) step with the held controls. Calls `progress` after every tick if set, and
/// stops early (throwing std::runtime_error("interrupted")) once `*stop` becomes true.
/// `on_tick`, if set, sees each record (used by tests). `threads` (>= 1; std::invalid_argument
/// otherwise) splits each tick's per-vehicle work (guidance, RK4, metrics, CSV text) across
/// that many threads: the records and files are identical for every thread count.
void run_in_process(const Scenario& scenario, RunRecorder& recorder,
                    const std::atomic<bool>* stop = nullptr,
                    const std::function<void(const RunProgress&)>& progress = {},
                    const std::function<void(const TickRecord&)>& on_tick = {}, int threads = 1);

}  // namespace swarm
