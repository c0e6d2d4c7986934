#include "sim/in_process_run.hpp"

#include <stdexcept>

namespace swarm {

void run_in_process(const Scenario& scenario, RunRecorder& recorder, const std::atomic<bool>* stop,
                    const std::function<void(const RunProgress&)>& progress,
                    const std::function<void(const TickRecord&)>& on_tick, int threads) {
  WorkerPool pool(threads);
  WorkerPool* const p = threads > 1 ? &pool : nullptr;
  Plant plant(scenario);
  SwarmGuidance guidance(scenario);
  guidance.set_pool(p);
  TickRecord record;
  std::vector<InputVector> controls;
  const std::int64_t steps = scenario.params.num_steps();
  for (std::int64_t k = 0; k <= steps; ++k) {
    if (stop != nullptr && stop->load()) throw std::runtime_error("interrupted");
    guidance.decide(plant, record, controls);
    recorder.record(record, p);
    if (on_tick) on_tick(record);
    if (k < steps) plant.step(controls, p);
    if (progress) progress(RunProgress{k + 1, steps + 1, record.t});
  }
}

}  // namespace swarm
