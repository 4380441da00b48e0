#include "cotrack/analysis/sampling_limit.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <limits>

#include "cotrack/analysis/convergence.hpp"
#include "cotrack/analysis/run_metrics.hpp"
#include "cotrack/sim/run.hpp"

namespace cotrack::analysis {
namespace {

double cpu_seconds() {
  timespec ts{};
  ::clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// The scenario a trial at T0 runs: the sampled law at T0, E sampled on the coarser of the
/// output grid and T0 (only E is needed; on that grid the fleet engine can take the run
/// whenever T0 ≥ the output period).
Scenario trial_scenario(const Scenario& scenario, double period_s) {
  Scenario s = scenario;
  if (s.controller.law == Law::continuous) s.controller.law = Law::sampled;
  s.controller.period_s = period_s;
  s.simulation.output_period_s = std::max(s.simulation.output_period_s, period_s);
  if (s.simulation.output_period_s > s.simulation.t_final_s) s.simulation.output_period_s = s.simulation.t_final_s;
  return s;
}

double robot_samples(const Scenario& s) {
  return s.num_robots() * (s.simulation.t_final_s / s.controller.period_s +
                           s.simulation.t_final_s / s.simulation.output_period_s + 1);
}

}  // namespace

ConvergenceCriterion ConvergenceCriterion::of(const Scenario& scenario) {
  return {convergence_threshold(scenario)};
}

double trial_robot_samples(const Scenario& scenario, double period_s) {
  return robot_samples(trial_scenario(scenario, period_s));
}

PeriodTrial try_period(const Scenario& scenario, double period_s, const ConvergenceCriterion& criterion) {
  const Scenario s = trial_scenario(scenario, period_s);
  PeriodTrial trial{period_s, 0.0, 0.0, false};
  RunOptions options;  // the run contract: the fleet engine where it is exact, the one divergence rule
  // A diverging loop spins ever faster: stop it once it is clearly lost in cost too.
  const double intervals = s.simulation.t_final_s / period_s;
  options.max_steps = static_cast<std::size_t>(std::max(2e5, 50 * intervals));
  const double start = cpu_seconds();
  const RunStream run = stream_run(s, [&](const Sample& sample) {
    const double e = max_formation_error(sample.shifted_poses);
    trial.final_error = e;
    trial.max_error = std::max(trial.max_error, e);
  }, options);
  trial.cpu_s = cpu_seconds() - start;
  trial.diverged = run.outcome.diverged;
  if (trial.diverged) trial.max_error = HUGE_VAL;
  trial.converged = !trial.diverged && trial.final_error < criterion.converged_error;
  return trial;
}

EmpiricalLimit empirical_sampling_limit(const Scenario& scenario, const EmpiricalLimitOptions& options) {
  EmpiricalLimit out;
  out.options = options;
  // CPU seconds per robot-sample, per engine, from the trials that ran to the end.
  struct Rate {
    double cpu_s = 0.0, samples = 0.0;
    double value() const { return samples > 0 ? std::max(cpu_s / samples, 1e-9) : 1.5e-6; }
  } rate[2];
  double first_tried = 0.0, best_error = HUGE_VAL, best_at = 0.0;
  // One trial, or nothing when its estimated cost exceeds what remains of the budget.
  auto trial = [&](double T0) -> std::optional<bool> {
    const Scenario s = trial_scenario(scenario, T0);
    const int engine = choose_engine(s, Engine::automatic).engine == Engine::fleet ? 1 : 0;
    const double estimate = robot_samples(s) * rate[engine].value();
    const double remaining = options.budget_cpu_s - out.cpu_s;
    if (estimate > remaining) {
      out.stopped = fmt::format(
          "the CPU budget (--empirical-budget {:g} s) stopped the search before T0 = {:.4g} s, whose run would "
          "cost about {:.2g} s ({:.2g} s remained)",
          options.budget_cpu_s, T0, estimate, std::max(0.0, remaining));
      return std::nullopt;
    }
    out.trials.push_back(try_period(scenario, T0, options.criterion));
    const PeriodTrial& t = out.trials.back();
    out.cpu_s += t.cpu_s;
    if (!t.diverged) rate[engine].cpu_s += t.cpu_s, rate[engine].samples += robot_samples(s);
    if (!t.diverged && t.final_error < best_error) best_error = t.final_error, best_at = T0;
    if (first_tried == 0.0) first_tried = T0;
    if (options.on_trial) options.on_trial(t);
    return t.converged;
  };
  const std::string criterion =
      fmt::format("E(t_final) < {:g} (analysis.threshold)", options.criterion.converged_error);
  const std::string remedies = "raise simulation.t_final, or set a larger analysis.threshold";
  auto none_converges = [&](double smallest) {
    out.reason = fmt::format("no sampling period from {:.4g} s down to {:.4g} s meets the criterion {}", first_tried,
                             smallest, criterion);
    if (std::isfinite(best_error))
      out.reason += fmt::format(" (the smallest E(t_final) was {:.3g}, at T0 = {:.4g} s)", best_error, best_at);
    out.reason += "; " + remedies;
  };

  // Lower end: the scenario's own period if it converges, else halve until one does.
  double lo = scenario.controller.period_s > 0 ? scenario.controller.period_s : 0.01;
  if (options.upper_bound_s > 0 && lo >= options.upper_bound_s) lo = 0.5 * options.upper_bound_s;
  double smallest_tried = lo;
  for (;;) {
    const std::optional<bool> ok = trial(lo);
    if (!ok) {
      if (out.trials.empty())
        out.reason = fmt::format("no period was simulated: {}", out.stopped);
      else
        none_converges(smallest_tried);
      return out;
    }
    smallest_tried = lo;
    if (*ok) break;
    lo *= 0.5;
    if (lo < 1e-6) {
      none_converges(smallest_tried);
      return out;
    }
  }
  out.limit_s = lo;
  // Upper end: the given bound if it fails, else double until a period fails.
  double hi = options.upper_bound_s > 0 ? options.upper_bound_s : 2 * lo;
  for (;;) {
    const std::optional<bool> ok = trial(hi);
    if (!ok) {
      out.reason = fmt::format("T0 = {:.4g} s meets the criterion {}, but the search stopped before a period that "
                               "fails was found, so the limit is somewhere above it",
                               lo, criterion);
      return out;
    }
    if (!*ok) break;
    lo = out.limit_s = hi;
    hi *= 2;
    if (hi > 1e4) {
      out.reason = fmt::format("every sampling period tried up to {:.4g} s meets the criterion {}", lo, criterion);
      return out;
    }
  }
  out.found = true;
  out.failing_s = hi;
  while ((hi - lo) > options.relative_tolerance * lo) {
    const double mid = std::sqrt(lo * hi);  // geometric: periods span decades
    const std::optional<bool> ok = trial(mid);
    if (!ok) break;  // found, with a wider bracket: `stopped` says so
    (*ok ? lo : hi) = mid;
  }
  out.limit_s = lo;
  out.failing_s = hi;
  return out;
}

}  // namespace cotrack::analysis
