#include "run_adapter.hpp"

namespace cotrack::python {

RunStream run_scenario(const Scenario& scenario, const RunObserver& observer, const RunBackstops& backstops,
                       const std::function<void(double)>& progress) {
  RunOptions options;
  options.engine = backstops.engine.engine;
  options.progress = progress;
  options.max_steps = backstops.max_steps;
  RunStream run = stream_run(scenario, observer, options);
  // The run was asked for the engine the request chose: why is the request's (what `auto`
  // found, or "--engine X: asked for"), not "asked for" of this second call.
  run.engine.why = backstops.engine.why;
  return run;
}

}  // namespace cotrack::python
