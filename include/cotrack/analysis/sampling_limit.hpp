#pragma once
// How far can the sampling period T0 of (cont-000) really go? Measured by simulation.
//
// Convergence criterion (stated in reports and docs/analysis.md): a period T0 *converges*
// from the scenario's initial state when the sampled closed loop (SP-CL-00), run over the
// scenario's horizon [0, t_final] through the run contract (sim/run.hpp, every sampling
// instant observed), does not diverge (the one rule of sim/divergence.hpp: every state
// finite, E within simulation.divergence_bound), finishes within a step budget of
// max(2·10⁵, 50 steps per sampling interval), and ends with a max formation error
// E(t_final) = max_i ‖(e_x, e_y, e_θ)_i‖ below `converged_error`: the scenario's
// analysis.threshold (analysis/convergence.hpp; 1e-3 by default).
//
// The empirical limit is the largest T0 that converges, bracketed from below by a period
// that converges (the scenario's own, halved until one does) and from above by one that
// does not (at most the exact limit of the θ̄-subsystem, beyond which the headings diverge),
// then bisected to a relative width of `relative_tolerance` (1%).
//
// Cost. The search is bounded by CPU time, not only by period: before each simulation its
// cost is estimated as robot-samples N·(t_final/T0 + outputs) times the CPU seconds per
// robot-sample measured on the search's own finished trials (1.5 µs before the first, the
// general simulator's rate, an upper bound of the fleet engine's), and a period whose
// estimate exceeds what remains of `budget_cpu_s` is not started: the search stops there
// and says so (EmpiricalLimit::stopped). No period meeting the criterion is an answer too
// (found = false, `reason` naming the criterion), never an exception.

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "cotrack/analysis/run_metrics.hpp"
#include "cotrack/sim/scenario.hpp"

namespace cotrack::analysis {

struct ConvergenceCriterion {
  double converged_error = kSettleThreshold;  ///< E(t_final) must end below this
  /// The scenario's: analysis.threshold in E's units (analysis/convergence.hpp).
  static ConvergenceCriterion of(const Scenario& scenario);
};

struct PeriodTrial {
  double period_s = 0.0;
  double final_error = 0.0;  ///< E(t_final), or E at the last sample before it stopped
  double max_error = 0.0;    ///< max over the run of E(t); inf when it diverged
  bool converged = false;
  bool diverged = false;     ///< stopped by the divergence rule or the step budget
  double cpu_s = 0.0;        ///< CPU seconds it took
};

/// Runs the scenario's sampled law (the scenario's law if sampled or naive-hold, else
/// sampled) at period T0 and judges it by `criterion`.
PeriodTrial try_period(const Scenario& scenario, double period_s,
                       const ConvergenceCriterion& criterion = {});

/// Robot-samples of one trial at T0: N·(t_final/T0 + outputs), the cost model above.
double trial_robot_samples(const Scenario& scenario, double period_s);

struct EmpiricalLimitOptions {
  ConvergenceCriterion criterion;
  double relative_tolerance = 0.01;
  double upper_bound_s = 0.0;  ///< a period known not to converge (e.g. the θ̄ limit); 0: search
  double budget_cpu_s = 5.0;   ///< CPU seconds for the whole search (`--empirical-budget`)
  /// Called after every trial with it and the search so far (progress on a terminal).
  std::function<void(const PeriodTrial&)> on_trial;
};

struct EmpiricalLimit {
  EmpiricalLimitOptions options;  ///< the criterion and tolerance it was found with, for reports
  bool found = false;         ///< a converging and a failing period bracket the limit
  std::string reason;         ///< when not found: why, one plain sentence
  double limit_s = 0.0;       ///< largest converging period found (lower end of the bracket)
  double failing_s = 0.0;     ///< smallest non-converging period found (upper end)
  std::vector<PeriodTrial> trials;  ///< every simulation run, in order
  double cpu_s = 0.0;         ///< CPU seconds the trials took
  /// Empty, or where the budget stopped the search: the period not started and its estimate
  /// (with found, the bracket is then wider than the tolerance).
  std::string stopped;
};

/// The search described above; never throws for a scenario analyze accepts.
EmpiricalLimit empirical_sampling_limit(const Scenario& scenario,
                                        const EmpiricalLimitOptions& options = {});

}  // namespace cotrack::analysis
