#pragma once
// The one place where the Python module starts a run of one scenario: every run of
// cotrack.simulate goes through run_scenario(), so that binding it to another engine entry
// point is one change here.
//
// It calls the library's run contract (cotrack/sim/run.hpp, stream_run), as `cotrack run`
// does: the engine check_run_request chose (`--engine`), the same observer of Samples at the
// same output times, and the outcome (finished, or diverged at t) as a value.

#include <functional>
#include <string>

#include "cotrack/sim/run.hpp"
#include "cotrack/sim/scenario.hpp"
#include "cotrack/use/requests.hpp"

namespace cotrack::python {

/// Runs `scenario` on the engine and under the backstops of `backstops` (check_run_request),
/// calling `observer` at every output; `progress` may throw to stop the run (the exception
/// propagates).
RunStream run_scenario(const Scenario& scenario, const RunObserver& observer, const RunBackstops& backstops,
                       const std::function<void(double)>& progress);

}  // namespace cotrack::python
