#pragma once
// What a command accepts of a scenario, and what a request would cost, said before it is
// started: the documented limits above which a request is refused (InputError naming the key
// or option to change) unless forced. docs/reliability.md says why each limit is where it is.
//
// The command line and the Python module (python/cotrack) both call these, so a request is
// refused, or run under the same backstops, with the same message wherever it is made.
//
// Cost of `cotrack run` (estimate_run), for N robots, horizon t_final, output period Δ:
//   outputs = ⌊t_final / Δ + 1e-9⌋ + 2 (the output times of sim/output_schedule.hpp, and one
//   to spare), rows = outputs · (2N + 1),
//   robot-samples = N · max(outputs, t_final / T0)             (sampled laws)
//                 = N · max(outputs, t_final · k · r / 3.3)    (continuous law (cont-00)),
// k = max(kv, kω), r the largest absolute row sum of H: Dormand–Prince is stable for
// h·|λ| ≲ 3.3 and |λ(kH)| ≤ k·r (Gershgorin).

#include <cmath>
#include <cstddef>
#include <functional>
#include <string>
#include <tuple>
#include <vector>

#include "cotrack/sim/run.hpp"
#include "cotrack/sim/scenario.hpp"
#include "cotrack/study/sweep.hpp"

namespace cotrack {

struct RequestLimits {
  /// Estimated bytes of CSV a command writes (4 GiB): 40 times the paper's example at
  /// 10^4 s; above it a typo (an output period of 1e-9 s) would fill a disk.
  static constexpr double max_output_bytes = 4.0 * 1024 * 1024 * 1024;
  /// Robot-samples of `cotrack run` (10^8, about 3 minutes at the general simulator's
  /// 1-2 µs per robot and sample); `cotrack fleet` is the engine for more.
  static constexpr double max_run_robot_samples = 1e8;
  /// Robot-intervals of `cotrack fleet` (10^11, about 20 minutes at 10 ns each on one core).
  static constexpr double max_fleet_robot_intervals = 1e11;
  /// Runs of one `cotrack sweep` process (10^6): each run is a whole simulation, and the
  /// writer keeps one slot per run in memory.
  static constexpr double max_sweep_runs = 1e6;
  /// Radians the leader turns over [0, t_final] (10^6, the paper's leader turns 80 rad in
  /// 100 s): its path is integrated at a few steps per radian.
  static constexpr double max_leader_turn_rad = 1e6;
  /// Periods of `cotrack analyze --sweep-period A:B:N` (1000): each is a simulation of the
  /// whole horizon (about 0.1 s for the paper's example, longer for slow periods).
  static constexpr int max_period_sweep_points = 1000;
  /// Robots for which `validate` and `analyze` decompose the dense N×N matrices of the graph
  /// (eigenvalues, SVDs: O(N³); 1000 robots take about 3 s, 7000 about 20 minutes).
  static constexpr int max_dense_robots = 1000;
  /// Bytes of memory a command may plan to allocate: half the machine's physical memory.
  static double max_memory_bytes();
};

/// "12.3 MB", "4.4 PB": a byte count for people.
std::string human_bytes(double bytes);
/// "2.5e+16" or "12500": a count for people.
std::string human_count(double n);

/// Refuses (InputError at `source`, `key`) unless `force` when `amount > limit`; the
/// message says `what` the request would cost, the limit, `change` (what to change) and
/// that --force overrides.
void refuse_above(double amount, double limit, const std::string& what, const std::string& source,
                  const std::string& key, const std::string& change, bool force);
/// The same, the limit shown in bytes.
void refuse_bytes_above(double amount, double limit, const std::string& what, const std::string& source,
                        const std::string& key, const std::string& change, bool force);

/// The largest |ω0(t)| × t_final, sampled at 1001 times of [0, t_final]: about how far the
/// leader turns. Refused above RequestLimits::max_leader_turn_rad, naming leader.omega.
double check_leader_turn(const Scenario& s, bool force);

/// Throws InputError (exit 2) naming the first imperfection key that is on (network.delay,
/// network.loss, network.compensation, sensing.noise, clocks, graph.schedule): for
/// `cotrack analyze`, whose certificates are the paper's ideal loop's, and which must never
/// silently judge the ideal loop instead.
void refuse_imperfections(const Scenario& s, const std::string& command);

/// Throws InputError naming controller.law when the continuous law is asked to run with an
/// imperfection: it has no sampling instants to delay, lose, skew or switch.
void refuse_continuous_with_imperfections(const Scenario& s);

/// Loads a scenario with the "key=value" overrides given (load_scenario_file or
/// load_scenario_text bound to its file or text, io/scenario_file.hpp).
using ScenarioLoader = std::function<Scenario(const std::vector<std::string>& overrides)>;

/// What a study (`cotrack sweep`, `cotrack compare`, the Python module's sweep) loads for each
/// run, its SweepSpec::load: `load` with the command's `overrides` then the run's own, refused
/// by refuse_continuous_with_imperfections.
ScenarioLoader study_loader(ScenarioLoader load, std::vector<std::string> overrides);

/// Throws InputError naming `drive` when a robot has a differential-drive base that
/// `command` would not saturate (`why` says what it does instead).
void refuse_drive(const Scenario& s, const std::string& command, const std::string& why);

/// What `cotrack run` will cost, from the scenario alone (the formulas above).
struct RunEstimate {
  double outputs = 0;        ///< output times
  double rows = 0;           ///< CSV rows of trajectory.csv and errors.csv
  double bytes = 0;          ///< their size (about 102 and 137 bytes a row on the paper's example)
  double robot_samples = 0;  ///< robots × (sampling intervals, or the continuous law's steps)
  const char* work_key = "controller.period";
};
RunEstimate estimate_run(const Scenario& s);

/// The backstops a run of `cotrack run` is simulated under, decided from the scenario.
struct RunBackstops {
  RunEstimate cost;
  /// The engine that runs it (sim/run.hpp, choose_engine).
  EngineChoice engine;
  /// Stop as diverged after this many integrator steps (unless forced).
  std::size_t max_steps = static_cast<std::size_t>(-1);
  /// Said to the user before the run (empty if nothing): T0 beyond the heading limit, where
  /// ρ(I − kω T0 H) ≥ 1 and the run will stop by the divergence rule.
  std::string note;
};

/// Checks a request of `cotrack run` (with --lyapunov if `lyapunov`, --force if `force`,
/// --engine `engine`) and returns its engine and backstops: InputError for what the run
/// refuses (an imperfection under the continuous law, --engine fleet where the fleet engine is
/// not exact, --lyapunov with Kanayama's law or a trigger) and for a cost above the limits.
RunBackstops check_run_request(const Scenario& s, bool lyapunov, bool force, Engine engine = Engine::automatic);

/// Checks a request of `cotrack analyze`: InputError for Kanayama's law, a trigger, an
/// imperfection, a drive, a leader turning too far, more than max_dense_robots robots.
void check_analyze_request(const Scenario& s, bool force);

/// What a `cotrack sweep` request would do in this process (its shard).
struct SweepCost {
  double runs = 0;    ///< runs × grid points, this shard's
  double bytes = 0;   ///< of CSV, about 60 bytes a row and 20 a parameter
  /// Said before the study (empty if nothing): reports of `cotrack run` the rows do not carry.
  std::string note;
};
/// Refuses more than max_sweep_runs runs (naming --runs) or max_output_bytes of CSV (naming
/// --out, `out`) unless `force`; loads the base scenario once for the note.
SweepCost check_sweep_request(const SweepSpec& spec, const std::string& out, bool force);

/// `--sweep-period A:B:N` of `cotrack analyze`: "A:B:N" → (A, B, N), InputError naming
/// --sweep-period unless 0 < A < B finite and N ≥ 2.
std::tuple<double, double, int> parse_period_sweep(const std::string& text);
/// Parses it and refuses more than max_period_sweep_points periods unless `force`.
void check_period_sweep(const std::string& text, bool force);

}  // namespace cotrack
