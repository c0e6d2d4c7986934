// In-process cost per UAV-tick as the swarm grows (BENCHMARKS.md "In-process scaling").
// A square lattice of N UAVs, 10 m apart at 20 m altitude, four static targets, gaussian3d
// repulsion (cut-off 9 rs = 27 m: ~23 neighbours each) — one tick = guidance + RK4 step.
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>

#include "sim/plant.hpp"
#include "sim/swarm_guidance.hpp"

namespace {

swarm::Scenario lattice_scenario(int n) {
  std::string text =
      "name: lattice\ndescription: benchmark lattice\n"
      "params: {repulsion: gaussian3d, psi_mode: antisymmetric, t_end: 1000, D: {l: 400, w: 400}}\n"
      "targets:\n  - {id: 1, x: 50, y: 50}\n  - {id: 2, x: -50, y: 50}\n"
      "  - {id: 3, x: 50, y: -50}\n  - {id: 4, x: -50, y: -50}\n"
      "uavs:\n";
  const int side = static_cast<int>(std::ceil(std::sqrt(n)));
  for (int i = 0; i < n; ++i) {
    const double x = 10.0 * (i % side - side / 2), y = 10.0 * (i / side - side / 2);
    text += "  - {id: " + std::to_string(i + 1) + ", x: " + std::to_string(x) +
            ", y: " + std::to_string(y) + ", z: 20, theta_deg: 45, v: 10}\n";
  }
  return swarm::parse_scenario(text, "lattice");
}

void BM_InProcessTick(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const swarm::Scenario scenario = lattice_scenario(n);
  swarm::Plant plant(scenario);
  swarm::SwarmGuidance guidance(scenario);
  swarm::TickRecord record;
  std::vector<swarm::InputVector> controls;
  const swarm::Plant initial = plant;
  for (auto _ : state) {
    guidance.decide(plant, record, controls);
    plant.step(controls);
    benchmark::DoNotOptimize(record.uavs.data());
    // Steady state: every iteration is the first tick again, so the lattice never collapses
    // onto the targets and the neighbour count stays what the comment above says.
    state.PauseTiming();
    plant = initial;
    state.ResumeTiming();
  }
  state.counters["uav_ticks_per_s"] =
      benchmark::Counter(static_cast<double>(n) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
}
BENCHMARK(BM_InProcessTick)->Arg(10)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
