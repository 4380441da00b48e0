// Google Benchmark suite: one paper-scenario run (sampled and continuous) through the core
// and through the fleet engine, and one sampling interval of a large fleet.

#include <benchmark/benchmark.h>

#include <numbers>

#include "cotrack/embedded_scenarios.hpp"
#include "cotrack/graph/generators.hpp"
#include "cotrack/io/scenario_file.hpp"
#include "cotrack/random/splitmix.hpp"
#include "cotrack/sim/closed_loop.hpp"
#include "cotrack/sim/fleet_engine.hpp"

using namespace cotrack;

namespace {

Scenario paper(Law law) {
  Scenario s = load_scenario_text(embedded::kPaperScenario, "<embedded paper scenario>");
  s.controller.law = law;
  return s;
}

/// One 100 s paper run by the core's simulate() (odeint Dormand–Prince, tolerances 1e-12).
void paper_core(benchmark::State& state, Law law) {
  const Scenario s = paper(law);
  for (auto _ : state) {
    std::size_t outputs = 0;
    simulate(s, [&](const Sample&) { ++outputs; });
    benchmark::DoNotOptimize(outputs);
  }
}
void BM_PaperCoreSampled(benchmark::State& state) { paper_core(state, Law::sampled); }
void BM_PaperCoreContinuous(benchmark::State& state) { paper_core(state, Law::continuous); }
BENCHMARK(BM_PaperCoreSampled)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperCoreContinuous)->Unit(benchmark::kMillisecond);

/// One 100 s paper run of the sampled law by the fleet engine, the leader included.
void BM_PaperEngine(benchmark::State& state) {
  const Scenario s = paper(Law::sampled);
  for (auto _ : state) {
    FleetEngine e = FleetEngine::from_scenario(s);
    e.run();
    benchmark::DoNotOptimize(e.shifted_pose(1));
  }
}
BENCHMARK(BM_PaperEngine)->Unit(benchmark::kMillisecond);

/// Same, the leader's track shared (how `cotrack sweep` runs every run of a grid point).
void BM_PaperEngineSharedTrack(benchmark::State& state) {
  const Scenario s = paper(Law::sampled);
  auto track = std::make_shared<LeaderTrack>(s.leader, s.controller.period_s, s.simulation.t_final_s, 5);
  for (auto _ : state) {
    FleetEngine e = FleetEngine::from_scenario(s, {}, track);
    e.run();
    benchmark::DoNotOptimize(e.shifted_pose(1));
  }
}
BENCHMARK(BM_PaperEngineSharedTrack)->Unit(benchmark::kMillisecond);

/// One sampling interval of N robots on random:3, threads = range(1).
void BM_LargeFleetInterval(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const std::size_t intervals = 1000;
  const Scenario s = paper(Law::sampled);
  auto track = std::make_shared<LeaderTrack>(s.leader, 0.04, intervals * 0.04, 5);
  std::vector<Pose> init(static_cast<std::size_t>(n));
  SplitMix64 rng(7);
  for (Pose& p : init) p = {2 * rng.uniform() - 1, -6.25 + 2 * rng.uniform() - 1, std::numbers::pi * (2 * rng.uniform() - 1)};
  FleetEngine e(track, Law::sampled, {1.0, 0.5}, random_graph(n, 3, 7), init, {}, {threads, 5});
  std::size_t k = 0;
  for (auto _ : state) {
    if (k == intervals) {
      state.PauseTiming();
      e = FleetEngine(track, Law::sampled, {1.0, 0.5}, random_graph(n, 3, 7), init, {}, {threads, 5});
      k = 0;
      state.ResumeTiming();
    }
    e.run_until(++k);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * n);
}
BENCHMARK(BM_LargeFleetInterval)->Args({1000, 1})->Args({100000, 1})->Args({100000, 2})->Args({1000000, 2})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
