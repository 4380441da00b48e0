#pragma once
// How far can the sampling period T0 of (cont-000) really go? Measured by simulation.
//
// Convergence criterion (stated in reports and docs/analysis.md): a period T0 *converges*
// from the scenario's initial state when the sampled closed loop (SP-CL-00), run over the
// scenario's horizon [0, t_final], stays finite, never exceeds `blowup_error` (in the
// formation error or any state component), finishes within a step budget of
// max(2·10⁵, 50 steps per sampling interval), and ends
// with a max formation error E(t_final) = max_i ‖(e_x, e_y, e_θ)_i‖ below
// `converged_error` (kSettleThreshold, the settling threshold of run summaries).
//
// The empirical limit is the largest T0 that converges, bracketed from below by a period
// that converges and from above by one that does not (at most the exact limit of the
// θ̄-subsystem, beyond which the headings diverge), then bisected to a relative width of
// `relative_tolerance` (1%).

#include <optional>
#include <vector>

#include "cotrack/analysis/run_metrics.hpp"
#include "cotrack/sim/scenario.hpp"

namespace cotrack::analysis {

struct ConvergenceCriterion {
  double converged_error = kSettleThreshold;  ///< E(t_final) must end below this
  double blowup_error = 1e6;      ///< a run whose E exceeds this is stopped as diverged
};

struct PeriodTrial {
  double period_s = 0.0;
  double final_error = 0.0;  ///< E(t_final), or E when stopped
  double max_error = 0.0;    ///< max over the run of E(t)
  bool converged = false;
};

/// Runs the scenario's sampled law (the scenario's law if sampled or naive-hold, else
/// sampled) at period T0 and judges it by `criterion`.
PeriodTrial try_period(const Scenario& scenario, double period_s,
                       const ConvergenceCriterion& criterion = {});

struct EmpiricalLimitOptions {
  ConvergenceCriterion criterion;
  double relative_tolerance = 0.01;
  double upper_bound_s = 0.0;  ///< a period known not to converge (e.g. the θ̄ limit); 0: search
};

struct EmpiricalLimit {
  EmpiricalLimitOptions options;  ///< the criterion and tolerance it was found with, for reports
  double limit_s = 0.0;       ///< largest converging period found (lower end of the bracket)
  double failing_s = 0.0;     ///< smallest non-converging period found (upper end)
  std::vector<PeriodTrial> trials;  ///< every simulation run, in order
};

/// Bisection as described above. Throws std::runtime_error if no converging period
/// is found down to 1e-6 s.
EmpiricalLimit empirical_sampling_limit(const Scenario& scenario,
                                        const EmpiricalLimitOptions& options = {});

}  // namespace cotrack::analysis
