#pragma once
// The subcommands of `cotrack`. Each registers its options on a CLI11 app and runs.

#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "cotrack/io/scenario_file.hpp"
#include "cotrack/sim/scenario.hpp"
#include "cotrack/use/requests.hpp"
#include "scenario_args.hpp"

namespace cotrack::cli {

/// Writes the scenario of `args` as it ran — its document with the --set overrides applied —
/// to `path`, a file in a run's staging folder (cotrack::write_scenario_yaml, io/run_writer.hpp).
void write_scenario_yaml(const std::filesystem::path& path, const ScenarioArgs& args);

// What the commands refuse of a scenario (cotrack/use/requests.hpp).
using cotrack::refuse_continuous_with_imperfections;
using cotrack::refuse_drive;
using cotrack::refuse_imperfections;

/// The scenario of `args` with further --set overrides, refused as above: what a study
/// (sweep, compare) loads for each of its runs or laws.
std::function<Scenario(const std::vector<std::string>& overrides)> study_loader(const ScenarioArgs& args);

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
Action add_plot_command(CLI::App& app);
Action add_view_command(CLI::App& app);
Action add_security_command(CLI::App& app);

}  // namespace cotrack::cli
