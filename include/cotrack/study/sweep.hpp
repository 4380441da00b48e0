#pragma once
// Parameter sweeps and Monte-Carlo studies of one scenario (`cotrack sweep`).
//
// A study is a grid of scenario variants times a number of random replicates:
//
// - every `--param KEY=A:B:N` (linear) or `KEY=A:B:N:log` (geometric) gives N values of a
//   scenario key (any key `cotrack run --set` accepts); the grid is their Cartesian product,
//   the first parameter varying slowest;
// - each grid point is run `runs` times; run r (0-based, grid point r / runs) has the seed
//   derive_seed(S, r), which draws its initial states (uniform in a disc of radius R around
//   the scenario's positions, headings uniform in (−π, π], with `--initial random:R`) and
//   its random graph (`--graph random:K`, seed derive_seed(seed_r, 1)) and the draws of its
//   imperfections (delay, loss, noise, clocks, graph schedule: the scenario's `seed` is
//   replaced by derive_seed(seed_r, 2)), so the runs of a grid point are a Monte-Carlo study.
//
// Metrics per run are those of analysis/run_metrics.hpp (final_error = E(t_final), the
// settling time below the grid point's analysis.threshold (analysis/convergence.hpp; its own
// `threshold` column, last), the decay rate over the second half), evaluated at the
// sampling instants t_k (for the paper scenario these are its output times). Sampled and
// naive-hold runs are carried by the fleet engine, the leader's track shared by all runs of
// a grid point, with network delay, loss and sensing noise; continuous runs, and runs with
// an imperfection the engine refuses (network.compensation, clocks, graph.schedule:
// fleet_engine_refusal), by the core's simulate(), at its output times. Every run goes through
// the run contract (sim/run.hpp, stream_run): the fleet engine asked for explicitly, with
// RunOptions::outputs_at_samples and the grid point's shared leader track; a divergence is the
// run's outcome (diverged = 1, no metrics), by the one rule of sim/divergence.hpp.
//
// Rows are written in run order whatever the thread count, each as soon as it and every
// earlier run are done, so an interrupted file is always a prefix of the full one; resuming
// drops a partial last line and continues after the last complete row. A shard I/M runs
// r ≡ I (mod M); the shards' rows, merged by run, are the unsharded file's rows.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cotrack/error.hpp"
#include "cotrack/graph/generators.hpp"
#include "cotrack/sim/fleet_engine.hpp"
#include "cotrack/sim/scenario.hpp"

namespace cotrack {

/// One `--param` range.
struct SweepParam {
  std::string key;
  double from = 0, to = 0;
  int count = 1;
  bool log = false;
  std::vector<double> values() const;
};

/// Parses "KEY=A:B:N" or "KEY=A:B:N:log" (A, B numbers, N ≥ 1; log needs A, B > 0).
/// Throws InputError with key "--param".
SweepParam parse_sweep_param(const std::string& text);

/// Parses "random:R" (R ≥ 0). Throws InputError with key "--initial".
double parse_initial_spec(const std::string& text);

/// Parses "I/M" (0 ≤ I < M). Throws InputError with key "--shard".
std::pair<int, int> parse_shard(const std::string& text);

struct SweepSpec {
  /// Loads the base scenario with extra "key=value" overrides (one grid point).
  std::function<Scenario(const std::vector<std::string>& overrides)> load;
  std::size_t runs = 1;              ///< replicates per grid point
  std::uint64_t seed = 0;
  std::optional<double> initial_radius;
  std::optional<GraphFamily> graph;
  std::vector<SweepParam> params;
  int threads = 1;
  int shard = 0, shards = 1;
  FleetEngineOptions engine;
};

struct SweepRunResult {
  std::size_t run = 0;
  std::uint64_t seed = 0;
  std::vector<double> values;  ///< one per param
  double final_error = 0;
  std::optional<double> settling_time;
  std::optional<double> decay_rate;
  bool diverged = false;
  double threshold = 0;  ///< the settling threshold the run was judged by (analysis/convergence.hpp)
};

struct SweepReport {
  std::size_t total_runs = 0;     ///< runs of the whole study
  std::size_t shard_runs = 0;     ///< runs of this shard
  std::size_t already_done = 0;   ///< rows found when resuming
  std::size_t written = 0;        ///< rows written now
};

/// Where a resumed study continues: its complete rows at the start of `text` (the CSV as
/// found), `done` of them, ending `keep_bytes` into it. A cut last line is dropped; a
/// header or row that this study (shard `shard` of `shards`, `shard_runs` runs) would not
/// have written is an InputError naming `path` and its line. Throws nothing else.
struct ResumePoint {
  std::size_t done = 0;
  std::uintmax_t keep_bytes = 0;
};
ResumePoint resume_point(std::string_view text, const std::string& path, const std::string& header,
                         std::size_t shard_runs, std::size_t shard, std::size_t shards);

class Sweep {
 public:
  /// Loads every grid point's scenario (InputError naming the --param key if a value is bad).
  explicit Sweep(SweepSpec spec);

  std::size_t total_runs() const noexcept { return grid_size_ * spec_.runs; }
  std::size_t grid_size() const noexcept { return grid_size_; }
  /// The CSV header line (no newline).
  std::string header() const;
  /// Runs one run of the study (any r < total_runs()); thread-safe.
  SweepRunResult run_one(std::size_t r) const;
  /// A result as one CSV line (no newline), numbers as every CSV writes them (io/csv.hpp: the
  /// shortest text that reads back).
  std::string format_row(const SweepRunResult& result) const;

  /// The runs of this shard (r ≡ shard mod shards).
  std::size_t shard_runs() const;
  /// Runs this shard's runs from its `first` on, `threads` at a time, and hands each result
  /// to `consume` in run order, on the calling thread, as soon as it and every earlier one
  /// are done. `consume` may throw to stop: the workers end the run they are in, and the
  /// exception propagates (so does a run's own).
  void for_each_result(std::size_t first, const std::function<void(const SweepRunResult&)>& consume) const;
  /// This shard's results in run order, in memory (`progress(done, total)` may throw to stop).
  std::vector<SweepRunResult> results(const std::function<void(std::size_t, std::size_t)>& progress = {}) const;

  /// Runs this shard's runs into `csv_path`. With `resume`, keeps the complete rows already
  /// there (the header must match) and continues; without, starts a new file.
  /// `progress(done, total)` is called from the writing thread.
  SweepReport run(const std::string& csv_path, bool resume,
                  const std::function<void(std::size_t, std::size_t)>& progress = {}) const;

 private:
  struct Point;
  const Point& point(std::size_t g) const;

  SweepSpec spec_;
  std::size_t grid_size_ = 1;
  std::vector<std::vector<double>> grid_values_;
  std::vector<std::shared_ptr<Point>> points_;
  std::uint64_t id_ = 0;  // unique per Sweep: keys each worker thread's copy of a grid point's scenario
};

}  // namespace cotrack
