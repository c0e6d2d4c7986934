// In-process cost per UAV-tick as the swarm grows (BENCHMARKS.md "In-process scaling").
// A square lattice of N UAVs, 10 m apart at 20 m altitude, four static targets, gaussian3d
// repulsion (cut-off 9 rs = 27 m: ~23 neighbours each).
//   BM_InProcessTick/N          one tick = guidance + RK4 step, from the first tick every time.
//   BM_InProcessRun/N/T/EVERY   a whole `swarm run --in-process --threads T --every EVERY` of
//                               the lattice (t_end = kRunTEnd): guidance, RK4, run metrics and
//                               trajectory.csv, as run_here() does it (the ticks are timed,
//                               as `swarm run` reports ticks/s; summary.json is not).
// `in_process_bench --emit-scenario N` prints the BM_InProcessRun scenario as YAML, so the same
// run can be timed through `swarm run`.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <unistd.h>

#include "sim/in_process_run.hpp"
#include "sim/plant.hpp"
#include "sim/swarm_guidance.hpp"

namespace {

constexpr double kRunTEnd = 0.5;  // [s] 51 ticks of dt = 0.01

std::string lattice_yaml(int n, double t_end) {
  std::string text =
      "name: lattice\ndescription: benchmark lattice\n"
      "params: {repulsion: gaussian3d, psi_mode: antisymmetric, t_end: " +
      std::to_string(t_end) +
      ", D: {l: 400, w: 400}}\n"
      "targets:\n  - {id: 1, x: 50, y: 50}\n  - {id: 2, x: -50, y: 50}\n"
      "  - {id: 3, x: 50, y: -50}\n  - {id: 4, x: -50, y: -50}\n"
      "uavs:\n";
  const int side = static_cast<int>(std::ceil(std::sqrt(n)));
  for (int i = 0; i < n; ++i) {
    const double x = 10.0 * (i % side - side / 2), y = 10.0 * (i / side - side / 2);
    text += "  - {id: " + std::to_string(i + 1) + ", x: " + std::to_string(x) +
            ", y: " + std::to_string(y) + ", z: 20, theta_deg: 45, v: 10}\n";
  }
  return text;
}

void BM_InProcessTick(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const swarm::Scenario scenario = swarm::parse_scenario(lattice_yaml(n, 1000.0), "lattice");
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

void BM_InProcessRun(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const std::int64_t every = state.range(2);
  const swarm::Scenario scenario = swarm::parse_scenario(lattice_yaml(n, kRunTEnd), "lattice");
  const std::filesystem::path out = std::filesystem::temp_directory_path() /
                                    ("in_process_bench." + std::to_string(::getpid()));
  const std::int64_t ticks = scenario.params.num_steps() + 1;
  for (auto _ : state) {
    swarm::RunRecorder recorder(scenario, out, every);
    swarm::run_in_process(scenario, recorder, nullptr, {}, {}, threads);
    // The ticks are timed, as `swarm run`'s "ticks/s" times them; summary.json is not.
    state.PauseTiming();
    benchmark::DoNotOptimize(recorder.finish({{"mode", "in-process"}}));
    state.ResumeTiming();
  }
  std::filesystem::remove_all(out);
  state.counters["uav_ticks_per_s"] = benchmark::Counter(
      static_cast<double>(n) * static_cast<double>(ticks) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
}
BENCHMARK(BM_InProcessRun)
    ->ArgNames({"n", "threads", "every"})
    ->Args({1000, 1, 1})
    ->Args({10000, 1, 1})
    ->Args({10000, 2, 1})
    ->Args({10000, 1, 10})
    ->Args({10000, 2, 10})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::strcmp(argv[1], "--emit-scenario") == 0) {
    std::cout << lattice_yaml(std::stoi(argv[2]), kRunTEnd);
    return 0;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
