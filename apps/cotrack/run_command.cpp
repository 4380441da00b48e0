// `cotrack run`: simulate one scenario and write its outputs.

#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>

#include "commands.hpp"
#include "cotrack/analysis/run_metrics.hpp"
#include "cotrack/io/run_writer.hpp"
#include "cotrack/io/staged_directory.hpp"
#include "cotrack/sim/closed_loop.hpp"
#include "plotting.hpp"
#include "terminal.hpp"

namespace cotrack::cli {
namespace {

struct RunArgs {
  ScenarioArgs scenario;
  std::string out;
  bool plot = false;
};

std::string format_optional(const nlohmann::ordered_json& v, const char* unit) {
  return v.is_null() ? std::string("never") : fmt::format("{:.4g}{}", v.get<double>(), unit);
}

void print_summary(const nlohmann::ordered_json& s, const std::filesystem::path& folder) {
  fmt::print("{} — {} law, kv = {}, kω = {}", s["name"].get<std::string>(),
             s["law"].get<std::string>(), s["kv"].get<double>(), s["komega"].get<double>());
  if (s["law"] != "continuous") fmt::print(", T0 = {} s", s["period"].get<double>());
  fmt::print(", {} robots, t_final = {} s\n", s["num_robots"].get<int>(),
             s["t_final"].get<double>());
  if (s["diverged"].get<bool>())
    fmt::print("  DIVERGED: {}\n", s["diverged_reason"].get<std::string>());
  fmt::print("  {:<6} {:>12} {:>12} {:>12} {:>12}\n", "robot", "ex", "ey", "etheta", "|e|");
  for (const auto& r : s["final_errors"])
    fmt::print("  {:<6} {:>12.3e} {:>12.3e} {:>12.3e} {:>12.3e}\n", r["robot"].get<int>(),
               r["ex"].get<double>(), r["ey"].get<double>(), r["etheta"].get<double>(),
               r["norm"].get<double>());
  fmt::print("  final max formation error  {:.3e}\n", s["final_max_error"].get<double>());
  fmt::print("  settling time (< 1e-3)     {}\n", format_optional(s["settling_time"], " s"));
  fmt::print("  decay rate (2nd half)      {}\n", format_optional(s["decay_rate"], " /s"));
  fmt::print("  outputs in {}\n", folder.string());
}

int run(const RunArgs& args) {
  Scenario scenario = load_scenario(args.scenario);
  const std::filesystem::path folder =
      args.out.empty() ? std::filesystem::path("cotrack-out") / scenario.name
                       : std::filesystem::path(args.out);

  StagedDirectory staged(folder);  // fails early (exit 2) if the folder cannot be written
  RunWriter writer(scenario, staged.staging());
  RunMetrics metrics;
  ProgressBar bar("simulating " + scenario.name);
  SimulationOptions options;
  options.progress = [&](double f) { bar.update(f); };

  bool diverged = false;
  std::string reason;
  try {
    simulate(scenario, [&](const Sample& s) {
      writer.add(s);
      metrics.add(s);
    }, options);
  } catch (const SimulationDiverged& e) {
    diverged = true;  // keep what was computed up to the divergence: it is a result too
    reason = e.what();
  }
  bar.finish();
  writer.close();
  const nlohmann::ordered_json summary = summary_json(scenario, metrics.summary(), diverged, reason);
  write_json(staged.file("summary.json"), summary);
  staged.commit();
  print_summary(summary, folder);

  if (args.plot) render_plots(folder);
  return diverged ? 1 : 0;
}

}  // namespace

Action add_run_command(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand(
      "run",
      "Simulate a scenario and write trajectory.csv, errors.csv and summary.json.\n"
      "With no SCENARIO, runs the paper's numerical example (built in).\n\n"
      "Examples:\n"
      "  cotrack run                                   # the paper's example, sampled law\n"
      "  cotrack run scenarios/paper.yaml --set controller.law=continuous\n"
      "  cotrack run my.yaml --out results/my --set controller.period=0.1 --plot");
  cmd->add_option("SCENARIO", args->scenario.path, "Scenario file (YAML); see docs/scenario-format.md");
  cmd->add_option("--out", args->out, "Output folder (default: cotrack-out/<scenario name>)");
  cmd->add_option("--set", args->scenario.sets,
                  "Override a scenario key, e.g. --set controller.period=0.1 "
                  "--set leader.omega='0.8+0.4*sin(t)' (repeatable)")
      ->type_name("KEY=VALUE");
  cmd->add_flag("--plot", args->plot,
                "Render the run's figures with Debian's python3-matplotlib after simulating");
  cmd->footer(
      "Outputs (one folder per run, written to a temporary name and renamed):\n"
      "  trajectory.csv  t,robot,x,y,theta,v,omega (robot 0 = leader)\n"
      "  errors.csv      t,robot,ex,ey,etheta,xbar,ybar,thetabar (robots 1..N)\n"
      "  summary.json    final errors, settling time, decay rate\n"
      "Exit status: 0 ok, 1 the run diverged (outputs up to the divergence are kept), 2 bad input.");
  return [args] { return run(*args); };
}

}  // namespace cotrack::cli
