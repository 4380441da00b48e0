#include "commands.hpp"
#include "cotrack/embedded_scenarios.hpp"
#include "cotrack/io/scenario_file.hpp"

namespace cotrack::cli {

Scenario load_scenario(const ScenarioArgs& args, const LoadOptions& options) {
  if (args.path.empty())
    return load_scenario_text(embedded::kPaperScenario, "<embedded paper scenario>", args.sets, options);
  return load_scenario_file(args.path, args.sets, options);
}

void refuse_imperfections(const Scenario& s, const std::string& command) {
  const Imperfections& m = s.imperfections;
  const char* key = m.network.has_delay()                              ? "network.delay"
                    : m.network.has_loss()                             ? "network.loss"
                    : m.network.compensation != Compensation::none     ? "network.compensation"
                    : m.noise.any()                                    ? "sensing.noise"
                    : !m.clocks.ideal()                                ? "clocks"
                    : !m.schedule.is_static()                          ? "graph.schedule"
                                                                       : nullptr;
  if (key)
    throw InputError({s.source, 0, key},
                     "cotrack " + command + " does not simulate this imperfection yet, and will not "
                     "silently run the ideal loop instead; remove the key (cotrack validate accepts it)");
}

}  // namespace cotrack::cli
