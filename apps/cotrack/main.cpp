// cotrack: distributed formation tracking of unicycle robots over directed graphs.
//
// Exit status: 0 success; 1 the run diverged or an internal error; 2 bad input (the one
// line printed names the file, the line and the key).

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <exception>
#include <map>

#include "budget.hpp"
#include "commands.hpp"
#include "cotrack/error.hpp"

namespace cotrack::cli {
// `cotrack monitor` (monitor_command.cpp); declared here rather than in commands.hpp, whose every
// includer would otherwise be rebuilt: move it there with the next change to that header.
Action add_monitor_command(CLI::App& app);
}  // namespace cotrack::cli

int main(int argc, char** argv) {
  // Past a file size limit (ulimit -f) a write then fails with EFBIG, which the writers
  // report and clean up after, instead of the process dying with its staging folder left.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{
      "cotrack — distributed formation tracking of unicycle robots over directed graphs.\n"
      "Implements the continuous law (cont-00) and the sampled-data law (cont-000) of\n"
      "Xu, Su, Cai, \"Cooperative global K-exponential tracking control of multiple mobile\n"
      "robots\". Start with:  cotrack run      (the paper's example, built in)",
      "cotrack"};
  app.require_subcommand(1);
  app.footer("Exit status: 0 ok, 1 diverged or internal error, 2 bad input.\n"
             "Run `cotrack COMMAND --help` for each command.");

  std::map<CLI::App*, cotrack::cli::Action> actions;
  auto add = [&](cotrack::cli::Action (*adder)(CLI::App&)) {
    cotrack::cli::Action action = adder(app);
    actions[app.get_subcommands({}).back()] = std::move(action);  // the one just added
  };
  add(&cotrack::cli::add_run_command);
  add(&cotrack::cli::add_validate_command);
  add(&cotrack::cli::add_analyze_command);
  add(&cotrack::cli::add_sweep_command);
  add(&cotrack::cli::add_compare_command);
  add(&cotrack::cli::add_fleet_command);
  add(&cotrack::cli::add_plant_command);
  add(&cotrack::cli::add_leader_command);
  add(&cotrack::cli::add_node_command);
  add(&cotrack::cli::add_launch_command);
  add(&cotrack::cli::add_monitor_command);
  add(&cotrack::cli::add_plot_command);
  add(&cotrack::cli::add_view_command);
  add(&cotrack::cli::add_security_command);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "cotrack: error: %s (see `cotrack --help`)\n", e.what());
    return 2;
  }

  try {
    for (auto& [sub, action] : actions)
      if (sub->parsed()) return action();
  } catch (const cotrack::InputError& e) {
    std::fprintf(stderr, "cotrack: error: %s\n", e.what());
    return 2;
  } catch (const cotrack::cli::Interrupted&) {
    std::fprintf(stderr, "cotrack: interrupted (Ctrl-C); nothing was written\n");
    return 130;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cotrack: internal error: %s\n", e.what());
    return 1;
  }
  return 1;
}
