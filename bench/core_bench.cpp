// Google Benchmark suite: one paper-scenario run (sampled and continuous) through the core
// (also with saturating differential-drive bases, Kanayama's law and event-triggered
// broadcasting) and through the fleet engine, one sampling interval of a large fleet (ideal, and with
// 30 % loss and sensing noise), and 1000 paper runs through the sweep (ideal, and with 30 %
// loss and sensing noise).

#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <numbers>

#include "cotrack/embedded_scenarios.hpp"
#include "cotrack/graph/generators.hpp"
#include "cotrack/io/scenario_file.hpp"
#include "cotrack/random/splitmix.hpp"
#include "cotrack/sim/closed_loop.hpp"
#include "cotrack/sim/fleet_engine.hpp"
#include "cotrack/sim/run.hpp"
#include "cotrack/study/sweep.hpp"
#include "cotrack/use/requests.hpp"
#include "cotrack/use/run_report.hpp"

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

/// What `cotrack run` computes of the paper's example, without writing it: the request's
/// checks, engine (auto: the fleet engine here) and backstops, the run through the run
/// contract, errors.csv's numbers and the report (metrics, summary.json). The Python module's cotrack.simulate does this and returns arrays
/// (bench/python_simulate.py; scripts/bench --only python compares the two).
void BM_PaperRunReport(benchmark::State& state) {
  const Scenario s = load_scenario_text(embedded::kPaperScenario, "<embedded paper scenario>");
  for (auto _ : state) {
    const RunBackstops backstops = check_run_request(s, false, false, Engine::automatic);
    RunReport report(s, false);
    RunOptions options;
    options.engine = backstops.engine.engine;
    options.max_steps = backstops.max_steps;
    double sum = 0;
    const RunStream run = stream_run(s, [&](const Sample& x) {
      for (std::size_t i = 1; i < x.poses.size(); ++i) sum += errors_at(x, i).error.ex;
      report.add(x);
    }, options);
    const std::string summary = report.summary(run).dump();
    benchmark::DoNotOptimize(sum);
    benchmark::DoNotOptimize(summary.data());
  }
}
BENCHMARK(BM_PaperRunReport)->Unit(benchmark::kMillisecond);

/// The same run with every robot on a differential-drive base that saturates the transient:
/// r = 0.1 m, L = 0.5 m, wheels up to 50 rad/s (5 m/s straight; the leader needs 42.6 rad/s),
/// so the plant applies (D1)-(D3) at every right-hand side and the sampled loop stops at
/// every saturation kink (sim/closed_loop.hpp). Issue 10 asks for at most 2x the ideal run.
void paper_core_saturated(benchmark::State& state, Law law, Saturation rule) {
  Scenario s = paper(law);
  for (RobotSpec& r : s.robots) r.drive = DriveSpec{0.1, 0.5, 50.0, rule, ""};
  for (auto _ : state) {
    std::size_t outputs = 0;
    simulate(s, [&](const Sample&) { ++outputs; });
    benchmark::DoNotOptimize(outputs);
  }
}
void BM_PaperCoreSampledSaturated(benchmark::State& state) {
  paper_core_saturated(state, Law::sampled, Saturation::clip);
}
void BM_PaperCoreSampledKeepCurvature(benchmark::State& state) {
  paper_core_saturated(state, Law::sampled, Saturation::keep_curvature);
}
void BM_PaperCoreContinuousSaturated(benchmark::State& state) {
  paper_core_saturated(state, Law::continuous, Saturation::clip);
}
BENCHMARK(BM_PaperCoreSampledSaturated)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperCoreSampledKeepCurvature)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperCoreContinuousSaturated)->Unit(benchmark::kMillisecond);

/// The rivals and the trigger on the same run (docs/compare.md, docs/trigger.md); issue 10 asks
/// for at most 2x the ideal sampled run. Kanayama with the gains scaled to the paper's speed
/// (K_y = 0.36, K_θ = 1.2: with the published ones the sampled robots spin); the trigger with
/// c0 = 0.01 (the leader predictor sends about 30 % of the samples, hold nearly all).
void paper_core_variant(benchmark::State& state, Law law, TriggerSpec trigger) {
  Scenario s = paper(law);
  s.controller.kanayama = {10.0, 0.36, 1.2};
  s.controller.trigger = trigger;
  for (auto _ : state) {
    std::size_t outputs = 0;
    simulate(s, [&](const Sample&) { ++outputs; });
    benchmark::DoNotOptimize(outputs);
  }
}
void BM_PaperCoreKanayamaSampled(benchmark::State& state) { paper_core_variant(state, Law::kanayama_sampled, {}); }
void BM_PaperCoreKanayama(benchmark::State& state) { paper_core_variant(state, Law::kanayama, {}); }
void BM_PaperCoreTriggerLeader(benchmark::State& state) {
  paper_core_variant(state, Law::sampled, {TriggerRule::threshold, 0.01, 0.0, 0.0, TriggerPredictor::leader});
}
void BM_PaperCoreTriggerHold(benchmark::State& state) {
  paper_core_variant(state, Law::sampled, {TriggerRule::threshold, 0.01, 0.0, 0.0, TriggerPredictor::hold});
}
BENCHMARK(BM_PaperCoreKanayamaSampled)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperCoreKanayama)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperCoreTriggerLeader)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperCoreTriggerHold)->Unit(benchmark::kMillisecond);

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

/// 30 % Bernoulli loss on every message and sensing noise σ = 0.001 on x, y and θ.
Imperfections loss_and_noise() {
  Imperfections imp;
  imp.network.loss_model = LossModel::bernoulli;
  imp.network.loss_probability = 0.3;
  imp.noise = {0.001, 0.001, 0.001};
  return imp;
}

/// One sampling interval of N robots on random:3, threads = range(1).
void large_fleet_interval(benchmark::State& state, const Imperfections& imperfections) {
  const int n = static_cast<int>(state.range(0));
  FleetEngineOptions o;
  o.threads = static_cast<int>(state.range(1));
  o.imperfections = imperfections;
  o.seed = 1;
  const std::size_t intervals = 1000;
  const Scenario s = paper(Law::sampled);
  auto track = std::make_shared<LeaderTrack>(s.leader, 0.04, intervals * 0.04, 5);
  std::vector<Pose> init(static_cast<std::size_t>(n));
  SplitMix64 rng(7);
  for (Pose& p : init) p = {2 * rng.uniform() - 1, -6.25 + 2 * rng.uniform() - 1, std::numbers::pi * (2 * rng.uniform() - 1)};
  FleetEngine e(track, Law::sampled, {1.0, 0.5}, random_graph(n, 3, 7), init, {}, o);
  std::size_t k = 0;
  for (auto _ : state) {
    if (k == intervals) {
      state.PauseTiming();
      e = FleetEngine(track, Law::sampled, {1.0, 0.5}, random_graph(n, 3, 7), init, {}, o);
      k = 0;
      state.ResumeTiming();
    }
    e.run_until(++k);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * n);
}
void BM_LargeFleetInterval(benchmark::State& state) { large_fleet_interval(state, {}); }
BENCHMARK(BM_LargeFleetInterval)->Args({1000, 1})->Args({100000, 1})->Args({100000, 2})->Args({1000000, 2})
    ->Unit(benchmark::kMillisecond);
/// The same with 30 % loss and noise (compare with BM_LargeFleetInterval in the same run),
/// and with each alone.
void BM_LargeFleetIntervalLossNoise(benchmark::State& state) { large_fleet_interval(state, loss_and_noise()); }
void BM_LargeFleetIntervalLoss(benchmark::State& state) {
  Imperfections imp = loss_and_noise();
  imp.noise = {};
  large_fleet_interval(state, imp);
}
void BM_LargeFleetIntervalNoise(benchmark::State& state) {
  Imperfections imp = loss_and_noise();
  imp.network = {};
  large_fleet_interval(state, imp);
}
BENCHMARK(BM_LargeFleetIntervalLossNoise)->Args({100000, 1})->Args({100000, 2})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LargeFleetIntervalLoss)->Args({100000, 1})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LargeFleetIntervalNoise)->Args({100000, 1})->Unit(benchmark::kMillisecond);

/// 1000 paper runs (100 s each) through the sweep on 2 threads, every run with its own draws:
/// `cotrack sweep --runs 1000 --seed 1 --threads 2` with the scenario's imperfections.
void paper_sweep(benchmark::State& state, const Imperfections& imperfections) {
  SweepSpec spec;
  spec.load = [&](const std::vector<std::string>&) {
    Scenario s = paper(Law::sampled);
    s.imperfections = imperfections;
    return s;
  };
  spec.runs = 1000;
  spec.seed = 1;
  spec.threads = 2;
  const std::string csv = (std::filesystem::temp_directory_path() / "cotrack_bench_sweep.csv").string();
  for (auto _ : state) {
    const Sweep sweep(spec);  // loads the scenario and computes the leader's track, as the CLI does
    benchmark::DoNotOptimize(sweep.run(csv, false).written);
  }
  std::remove(csv.c_str());
}
void BM_PaperSweep1000(benchmark::State& state) { paper_sweep(state, {}); }
void BM_PaperSweep1000LossNoise(benchmark::State& state) { paper_sweep(state, loss_and_noise()); }
BENCHMARK(BM_PaperSweep1000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PaperSweep1000LossNoise)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
