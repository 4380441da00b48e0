#pragma once
// What `cotrack run` reports of one run, computed from its outputs as they come, so that the
// command line (which writes them to a run folder) and the Python module (which returns
// them as arrays) report the same numbers:
//
// - errors_at(sample, i) (analysis/follower_errors.hpp): robot i's row of errors.csv;
// - RunReport: the run metrics (analysis/run_metrics.hpp), the drive and body reports, and
//   with `lyapunov` the Lyapunov functions and the checks of Theorems 1–3 along the run
//   (analysis/lyapunov_monitor.hpp), then summary.json in the schema of docs/outputs.md.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cotrack/analysis/bodies.hpp"
#include "cotrack/analysis/drive_metrics.hpp"
#include "cotrack/analysis/follower_errors.hpp"
#include "cotrack/analysis/lyapunov_monitor.hpp"
#include "cotrack/analysis/run_metrics.hpp"
#include "cotrack/analysis/scenario_analysis.hpp"
#include "cotrack/io/run_writer.hpp"
#include "cotrack/sim/closed_loop.hpp"
#include "cotrack/sim/run.hpp"

namespace cotrack {

/// What `cotrack run` notes after a fleet-engine run whose largest turn per interval was
/// `max_turn_rad` (empty below 0.5 rad, where its quadrature is at rounding level).
std::string fleet_turn_note(double max_turn_rad);

class RunReport {
 public:
  /// With `lyapunov`, the Lyapunov functions are evaluated at every output when the
  /// scenario's constants exist (every assumption holds), and said unavailable otherwise.
  RunReport(const Scenario& scenario, bool lyapunov);
  RunReport(const RunReport&) = delete;
  RunReport& operator=(const RunReport&) = delete;

  /// Takes one output; returns its row of lyapunov.csv when the functions are evaluated.
  std::optional<analysis::LyapunovRow> add(const Sample& sample);

  /// lyapunov was asked and the constants exist: rows come from add().
  bool lyapunov_available() const noexcept { return monitor_.has_value(); }
  /// Why not, when lyapunov was asked and is not available.
  const std::string& lyapunov_reason() const noexcept { return reason_; }
  const analysis::LyapunovChecks* checks() const { return monitor_ ? &monitor_->checks() : nullptr; }
  /// The leader asks more than a robot's drive gives (computed once, up front).
  const std::optional<LeaderDemand>& demand() const noexcept { return demand_; }
  std::vector<RobotDriveSummary> drives() const { return drive_.summary(); }
  BodiesSummary bodies() const { return bodies_.summary(); }

  /// summary.json of `cotrack run` for the run `run` (its outcome, network, engine): the common
  /// keys (summary_json, engine "simulator": the schema of a run summary), then lyapunov and
  /// violations (if asked), network, run_engine and max_turn_per_interval (when the fleet
  /// engine ran), drive (with a drive), bodies (with safety or arena).
  nlohmann::ordered_json summary(const RunStream& run) const;

 private:
  const Scenario& scenario_;
  bool lyapunov_ = false;
  analysis::ScenarioAnalysis analysis_;
  std::optional<analysis::LyapunovMonitor> monitor_;
  std::string reason_;
  RunMetrics metrics_;
  DriveMetrics drive_;
  BodyMetrics bodies_;
  std::optional<LeaderDemand> demand_;
};

}  // namespace cotrack
