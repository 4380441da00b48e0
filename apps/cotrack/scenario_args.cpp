#include "commands.hpp"

#include "cotrack/io/network_report.hpp"
#include "cotrack/io/run_writer.hpp"
#include "cotrack/embedded_scenarios.hpp"
#include "cotrack/io/scenario_file.hpp"

namespace cotrack::cli {

Scenario load_scenario(const ScenarioArgs& args, const LoadOptions& options) {
  if (args.path.empty())
    return load_scenario_text(embedded::kPaperScenario, "<embedded paper scenario>", args.sets, options);
  return load_scenario_file(args.path, args.sets, options);
}

void write_scenario_yaml(const std::filesystem::path& path, const ScenarioArgs& args) {
  cotrack::write_scenario_yaml(path, args.path, args.sets);
}

void refuse_off_network_laws(const Scenario& s, const std::string& command) {
  if (s.controller.law == Law::continuous || is_kanayama(s.controller.law))
    throw InputError({s.source, 0, "controller.law"},
                     "cotrack " + command + " runs a sampled-data law of the paper (sampled or naive-hold) over the "
                     "network, which delivers samples" +
                         (is_kanayama(s.controller.law) ? std::string("; Kanayama's law needs the leader's pose at every "
                                                                       "robot and is not run on the network yet")
                                                        : std::string()));
  if (!s.controller.trigger.periodic())
    throw InputError({s.source, 0, "controller.trigger"},
                     "cotrack " + command + " broadcasts at every T0; event-triggered broadcasting is simulated by "
                     "cotrack run only (remove controller.trigger)");
}

std::function<Scenario(const std::vector<std::string>& overrides)> study_loader(const ScenarioArgs& args) {
  return cotrack::study_loader(
      [path = args.path](const std::vector<std::string>& sets) { return load_scenario(ScenarioArgs{path, sets}); },
      args.sets);
}

}  // namespace cotrack::cli
