#pragma once
// Options shared by the commands that read a scenario: the SCENARIO file and its --set
// overrides, registered by one helper with one wording (as dds_args.hpp does for DDS), and
// the loading of what they name (scenario_args.cpp).

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "cotrack/io/scenario_file.hpp"
#include "cotrack/sim/scenario.hpp"

namespace cotrack::cli {

struct ScenarioArgs {
  std::string path;                ///< empty: the embedded paper scenario
  std::vector<std::string> sets;   ///< --set KEY=VALUE
};

/// What one command says of its scenario options beyond the shared wording.
struct ScenarioOptionText {
  /// What the command takes from the file, e.g. " for the leader, gains, period and duration".
  std::string reads;
  /// What an override applies to when the command runs several: " for every run".
  std::string each;
  /// SCENARIO must be given (no default scenario).
  bool required = false;
};

/// Registers SCENARIO (positional) and --set KEY=VALUE (repeatable) on `cmd`, into `a`.
inline void add_scenario_options(CLI::App* cmd, ScenarioArgs& a, const ScenarioOptionText& text = {}) {
  CLI::Option* file =
      cmd->add_option("SCENARIO", a.path,
                      "Scenario file (YAML, docs/scenario-format.md)" + text.reads +
                          (text.required ? std::string() : std::string("; default: the paper's example")));
  if (text.required) file->required();
  cmd->add_option("--set", a.sets,
                  "Override a scenario key" + text.each +
                      ", e.g. --set controller.period=0.1 --set leader.omega='0.8+0.4*sin(t)' (repeatable)")
      ->type_name("KEY=VALUE");
}

/// Loads the scenario named by the arguments (the embedded paper scenario if none).
Scenario load_scenario(const ScenarioArgs& args, const LoadOptions& options = {});

}  // namespace cotrack::cli
