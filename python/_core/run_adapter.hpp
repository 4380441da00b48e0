#pragma once
// The one place where the Python module starts a run of one scenario: every run of
// cotrack.simulate goes through run_scenario(), so that binding it to another engine entry
// point is one change here.
//
// Today it calls the library's run contract (cotrack/sim/run.hpp, stream_run): the engine
// that `cotrack run --engine` picks, the same observer of Samples at the same output times,
// and the outcome (finished, or diverged at t) as a value.

#include <functional>
#include <string>

#include "cotrack/io/requests.hpp"
#include "cotrack/sim/closed_loop.hpp"
#include "cotrack/sim/scenario.hpp"

namespace cotrack::python {

struct AdaptedRun {
  SimulationReport network;
  bool diverged = false;
  double diverged_at_s = 0.0;
  std::string reason;       ///< why it diverged (summary.json's diverged_reason)
  std::string engine;       ///< the engine that ran: "general" or "fleet"
  std::string engine_why;   ///< why that one
  std::string facts_engine; ///< summary.json's "engine" key
};

/// Runs `scenario` under `backstops`, calling `observer` at every output; `progress` may
/// throw to stop the run (the exception propagates). `engine` is "auto", "general" or
/// "fleet" (validated by the caller).
AdaptedRun run_scenario(const Scenario& scenario, const std::function<void(const Sample&)>& observer,
                        const RunBackstops& backstops, const std::function<void(double)>& progress,
                        const std::string& engine);

}  // namespace cotrack::python
