#pragma once
// `cotrack analyze --sweep-period A:B:N` (and the Python module's analyze(sweep_period=...)):
// the scenario's sampled loop tried at N periods spaced logarithmically in [A, B]
// (analysis/spacing.hpp), each judged by the scenario's convergence criterion
// (analysis::try_period, analysis::ConvergenceCriterion::of). The command line writes the
// trials to sampling.csv, the Python module returns them as arrays.

#include <cstddef>
#include <functional>
#include <vector>

#include "cotrack/analysis/sampling_limit.hpp"
#include "cotrack/sim/scenario.hpp"

namespace cotrack {

/// The trials at the N periods, in increasing order; `progress(k, N)` after trial k (1..N).
/// An exception from `progress` stops the sweep.
std::vector<analysis::PeriodTrial> sweep_periods(
    const Scenario& scenario, double from_s, double to_s, int count,
    const std::function<void(std::size_t done, std::size_t total)>& progress = {});

}  // namespace cotrack
