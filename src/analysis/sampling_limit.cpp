#include "cotrack/analysis/sampling_limit.hpp"

#include <cmath>
#include <stdexcept>

#include "cotrack/analysis/run_metrics.hpp"
#include "cotrack/sim/closed_loop.hpp"

namespace cotrack::analysis {
namespace {
struct BlowUp {};  // thrown from the observer to stop a run that has clearly diverged
}  // namespace

PeriodTrial try_period(const Scenario& scenario, double period_s,
                       const ConvergenceCriterion& criterion) {
  Scenario s = scenario;
  if (s.controller.law == Law::continuous) s.controller.law = Law::sampled;
  s.controller.period_s = period_s;
  // Only E(t) is needed: sample it on the coarser of the two grids to keep trials cheap.
  s.simulation.output_period_s = std::max(s.simulation.output_period_s, period_s);
  if (s.simulation.output_period_s > s.simulation.t_final_s)
    s.simulation.output_period_s = s.simulation.t_final_s;
  PeriodTrial trial{period_s, 0.0, 0.0, false};
  bool finished = true;
  SimulationOptions options;
  // A diverging loop spins ever faster; stop it once it is clearly lost, in state or in cost.
  options.max_abs_state = criterion.blowup_error;
  const double intervals = s.simulation.t_final_s / period_s;
  options.max_steps = static_cast<std::size_t>(std::max(2e5, 50 * intervals));
  try {
    simulate(s, [&](const Sample& sample) {
      const double e = max_formation_error(sample.shifted_poses);
      trial.final_error = e;
      trial.max_error = std::max(trial.max_error, std::isfinite(e) ? e : HUGE_VAL);
      if (!(e <= criterion.blowup_error)) throw BlowUp{};
    }, options);
  } catch (const BlowUp&) {
    finished = false;
  } catch (const SimulationDiverged&) {
    finished = false;
    trial.max_error = HUGE_VAL;
  }
  trial.converged = finished && trial.final_error < criterion.converged_error;
  return trial;
}

EmpiricalLimit empirical_sampling_limit(const Scenario& scenario,
                                        const EmpiricalLimitOptions& options) {
  EmpiricalLimit out;
  out.options = options;
  auto trial = [&](double T0) {
    out.trials.push_back(try_period(scenario, T0, options.criterion));
    return out.trials.back().converged;
  };
  // Lower end: the scenario's own period if it converges, else halve until one does.
  double lo = scenario.controller.period_s > 0 ? scenario.controller.period_s : 0.01;
  if (options.upper_bound_s > 0 && lo >= options.upper_bound_s) lo = 0.5 * options.upper_bound_s;
  while (!trial(lo)) {
    lo *= 0.5;
    if (lo < 1e-6) throw std::runtime_error("no sampling period down to 1e-6 s converges");
  }
  // Upper end: the given bound if it fails, else double until a period fails.
  double hi = options.upper_bound_s > 0 ? options.upper_bound_s : 2 * lo;
  while (trial(hi)) {
    lo = hi;
    hi *= 2;
    if (hi > 1e4) throw std::runtime_error("sampling periods up to 1e4 s all converge");
  }
  while ((hi - lo) > options.relative_tolerance * lo) {
    const double mid = std::sqrt(lo * hi);  // geometric: periods span decades
    (trial(mid) ? lo : hi) = mid;
  }
  out.limit_s = lo;
  out.failing_s = hi;
  return out;
}

}  // namespace cotrack::analysis
