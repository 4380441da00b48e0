#include "run_adapter.hpp"

#include <cmath>
#include <stdexcept>

namespace cotrack::python {

AdaptedRun run_scenario(const Scenario& scenario, const std::function<void(const Sample&)>& observer,
                        const RunBackstops& backstops, const std::function<void(double)>& progress,
                        const std::string& engine) {
  // Until the run contract (cotrack/sim/run.hpp) is merged, the general simulator, as
  // `cotrack run` calls it.
  if (engine == "fleet")
    throw std::invalid_argument("engine='fleet' is not available in this build (only 'auto' and 'general')");
  AdaptedRun out;
  out.engine = "general";
  out.engine_why = "the general simulator runs every scenario";
  out.facts_engine = "simulator";
  SimulationOptions options;
  options.progress = progress;
  options.max_abs_state = backstops.max_abs_state;
  options.max_steps = backstops.max_steps;
  try {
    out.network = simulate(scenario, observer, options);
  } catch (const SimulationDiverged& e) {
    out.diverged = true;
    out.diverged_at_s = e.time();
    out.reason = e.what();
  }
  return out;
}

}  // namespace cotrack::python
