#pragma once
// The subcommands of `cotrack`. Each registers its options on a CLI11 app and runs.

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "cotrack/io/scenario_file.hpp"
#include "cotrack/sim/scenario.hpp"

namespace cotrack::cli {

/// Options shared by commands that read a scenario.
struct ScenarioArgs {
  std::string path;                ///< empty: the embedded paper scenario
  std::vector<std::string> sets;   ///< --set KEY=VALUE
};

/// Loads the scenario named by the arguments (the embedded paper scenario if none).
Scenario load_scenario(const ScenarioArgs& args, const LoadOptions& options = {});

/// Throws InputError (exit 2) naming the first imperfection key that is on (network.delay,
/// network.loss, network.compensation, sensing.noise, clocks, graph.schedule): for
/// `cotrack analyze`, whose certificates are the paper's ideal loop's, and which must never
/// silently judge the ideal loop instead.
void refuse_imperfections(const Scenario& s, const std::string& command);

/// Throws InputError naming controller.law when the continuous law is asked to run with an
/// imperfection: it has no sampling instants to delay, lose, skew or switch.
void refuse_continuous_with_imperfections(const Scenario& s);
/// The scenario of `args` with further --set overrides, refused as above: what a study
/// (sweep, compare) loads for each of its runs or laws.
std::function<Scenario(const std::vector<std::string>& overrides)> study_loader(const ScenarioArgs& args);

/// Throws InputError naming `drive` when a robot has a differential-drive base that
/// `command` would not saturate (`why` says what it does instead).
void refuse_drive(const Scenario& s, const std::string& command, const std::string& why);
/// `cotrack node` and `cotrack launch` run the paper's sampled-data laws over the network, every
/// T0: InputError (controller.law, controller.trigger) for the continuous law, Kanayama's law
/// (which needs the leader's pose at every robot) and an event trigger.
void refuse_off_network_laws(const Scenario& s, const std::string& command);

/// A subcommand's action, run after parsing; returns the exit status.
using Action = std::function<int()>;

Action add_run_command(CLI::App& app);
Action add_validate_command(CLI::App& app);
Action add_analyze_command(CLI::App& app);
Action add_sweep_command(CLI::App& app);
Action add_compare_command(CLI::App& app);
Action add_fleet_command(CLI::App& app);
Action add_plant_command(CLI::App& app);
Action add_leader_command(CLI::App& app);
Action add_node_command(CLI::App& app);
Action add_launch_command(CLI::App& app);

}  // namespace cotrack::cli
