#include "commands.hpp"
#include "cotrack/embedded_scenarios.hpp"
#include "cotrack/io/scenario_file.hpp"

namespace cotrack::cli {

Scenario load_scenario(const ScenarioArgs& args, const LoadOptions& options) {
  if (args.path.empty())
    return load_scenario_text(embedded::kPaperScenario, "<embedded paper scenario>", args.sets, options);
  return load_scenario_file(args.path, args.sets, options);
}

}  // namespace cotrack::cli
