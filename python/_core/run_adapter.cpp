#include "run_adapter.hpp"

namespace cotrack::python {

RunStream run_scenario(const Scenario& scenario, const RunObserver& observer, const RunBackstops& backstops,
                       const std::function<void(double)>& progress) {
  RunOptions options;
  options.engine = backstops.engine.engine;
  options.progress = progress;
  options.max_steps = backstops.max_steps;
  return stream_run(scenario, observer, options);
}

}  // namespace cotrack::python
