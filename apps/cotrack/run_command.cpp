// `cotrack run`: simulate one scenario and write its outputs.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <stdexcept>

#include "commands.hpp"
#include "budget.hpp"
#include "cotrack/analysis/bodies.hpp"
#include "cotrack/analysis/certificates.hpp"
#include "cotrack/analysis/drive_metrics.hpp"
#include "cotrack/analysis/lyapunov_monitor.hpp"
#include "cotrack/analysis/run_metrics.hpp"
#include "cotrack/analysis/scenario_analysis.hpp"
#include "cotrack/io/analysis_json.hpp"
#include "cotrack/csv.hpp"
#include "cotrack/io/body_report.hpp"
#include "cotrack/io/mcap_writer.hpp"
#include "cotrack/io/network_report.hpp"
#include "cotrack/io/run_writer.hpp"
#include "cotrack/io/staged_directory.hpp"
#include "cotrack/runtime/run_recording.hpp"
#include "cotrack/sim/closed_loop.hpp"
#include "cotrack/sim/run.hpp"
#include "cotrack/use/requests.hpp"
#include "cotrack/use/run_report.hpp"
#include "plotting.hpp"
#include "terminal.hpp"

namespace cotrack::cli {
namespace {

struct RunArgs {
  ScenarioArgs scenario;
  std::string out;
  bool plot = false;
  bool lyapunov = false;
  bool force = false;
  std::string engine = "auto";
  std::string mcap;  // --mcap FILE: the run as the fleet's ROS 2 topics (docs/recording.md)
};

/// lyapunov.csv (--lyapunov), written from the rows the RunReport evaluates.
class LyapunovCsv {
 public:
  LyapunovCsv(const RunReport& report, const std::filesystem::path& folder) {
    if (!report.lyapunov_available()) return;
    csv_.emplace(folder / "lyapunov.csv");
    csv_->write("t,V0,V1,W1,W3,Omega,norm,kexp_bound\n");
  }
  void add(const analysis::LyapunovRow& r) {
    csv_->write(csv_row(r.t, r.V0, r.V1, r.W1, r.W3, r.Omega, r.norm, r.kexp_bound));
  }
  void close() {
    if (csv_) csv_->close();
  }

 private:
  std::optional<TextFile> csv_;
};

void print_claim(const char* what, const analysis::ClaimCheck& c) {
  // Samples without a comparison (a side not finite, e.g. M0 overflowed) are said, never
  // counted as holding.
  const std::string skipped =
      c.not_compared > 0 ? fmt::format("; {} samples not compared, a side not finite", c.not_compared) : "";
  if (!c.applies) {
    fmt::print("  {:<34} not checked: {}\n", what, c.why_not);
  } else if (c.comparisons == 0) {
    fmt::print("  {:<34} NOT COMPARED at any sample{}\n", what, skipped);
  } else if (c.violations == 0) {
    fmt::print("  {:<34} holds over {} comparisons (worst margin {:.3g} at t = {:.4g} s){}\n", what,
               c.comparisons, c.worst_margin, c.worst_at_s, skipped);
  } else {
    fmt::print("  {:<34} VIOLATED {} times of {} (worst margin {:.3g} at t = {:.4g} s){}  <-- a bug, or an error in "
               "the paper\n",
               what, c.violations, c.comparisons, c.worst_margin, c.worst_at_s, skipped);
  }
}

std::string format_optional(const nlohmann::ordered_json& v, const char* unit) {
  return v.is_null() ? std::string("never") : fmt::format("{:.4g}{}", v.get<double>(), unit);
}

void print_summary(const Scenario& scenario, const nlohmann::ordered_json& s, const std::filesystem::path& folder) {
  if (s.contains("kanayama"))
    fmt::print("{} — {} law, kx = {}, ky = {}, kθ = {}", s["scenario"].get<std::string>(),
               s["law"].get<std::string>(), s["kanayama"]["kx"].get<double>(), s["kanayama"]["ky"].get<double>(),
               s["kanayama"]["ktheta"].get<double>());
  else
    fmt::print("{} — {} law, kv = {}, kω = {}", s["scenario"].get<std::string>(),
               s["law"].get<std::string>(), s["kv"].get<double>(), s["komega"].get<double>());
  if (s["law"] != "continuous" && s["law"] != "kanayama") fmt::print(", T0 = {} s", s["period_s"].get<double>());
  // The header says what ran: the scenario's horizon, and where the outputs end when that is
  // not t_final (a divergence, or an output grid that does not reach it).
  const double t_final = scenario.simulation.t_final_s;
  fmt::print(", {} robots, t_final = {} s\n", s["num_robots"].get<int>(), t_final);
  if (s["diverged"].get<bool>())
    fmt::print("  DIVERGED at t = {} s (outputs up to {} s kept): {}\n", s["diverged_at_s"].get<double>(),
               s["t_final_s"].get<double>(), s["diverged_reason"].get<std::string>());
  else if (const double last = last_output_time(scenario); last != t_final)
    fmt::print("  outputs end at {} s: t_final = {} s is not a multiple of simulation.output_period = {} s\n", last,
               t_final, scenario.simulation.output_period_s);
  fmt::print("  {:<6} {:>12} {:>12} {:>12} {:>12}\n", "robot", "ex", "ey", "etheta", "|e|");
  for (const auto& r : s["final_errors"])
    fmt::print("  {:<6} {:>12.3e} {:>12.3e} {:>12.3e} {:>12.3e}\n", r["robot"].get<int>(),
               r["ex"].get<double>(), r["ey"].get<double>(), r["etheta"].get<double>(),
               r["norm"].get<double>());
  fmt::print("  final max formation error  {:.3e}\n", s["final_max_error"].get<double>());
  fmt::print("  {:<27}{}\n", fmt::format("settling time (< {:g})", s["settling_threshold"].get<double>()),
             format_optional(s["settling_time_s"], " s"));
  fmt::print("  decay rate (2nd half)      {}\n", format_optional(s["decay_rate_per_s"], " /s"));
  fmt::print("  outputs in {}\n", folder.string());
}

int run(const RunArgs& args) {
  const std::optional<Engine> requested = parse_engine(args.engine);
  if (!requested)
    throw InputError({"--engine", 0, "--engine"}, "expected auto, general or fleet, got \"" + args.engine + "\"");
  Scenario scenario = load_scenario(args.scenario);
  // What the run refuses and costs, and its engine, before anything is started or written
  // (cotrack/use/requests.hpp; --engine fleet on a scenario it cannot run exactly is refused,
  // naming the key).
  const RunBackstops backstops = check_run_request(scenario, args.lyapunov, args.force, *requested);
  const RunEstimate& cost = backstops.cost;
  if (cost.robot_samples > 1e7 || cost.bytes > 1e9)
    fmt::print(stderr, "cotrack: run: about {} robot-samples (~{:.2g} s) and {} rows ({}) of CSV\n",
               human_count(cost.robot_samples), cost.robot_samples * 1.5e-6, human_count(cost.rows),
               human_bytes(cost.bytes));
  const std::filesystem::path folder =
      args.out.empty() ? std::filesystem::path("cotrack-out") / scenario.name
                       : std::filesystem::path(args.out);

  StagedDirectory staged(folder);  // fails early (exit 2) if the folder cannot be written
  RunWriter writer(scenario, staged.staging());
  write_scenario_yaml(staged.file("scenario.yaml"), args.scenario);
  ProgressBar bar("simulating " + scenario.name);
  InterruptScope interrupt;  // Ctrl-C: stop at the next progress report, remove the staging folder
  RunOptions options;
  options.engine = backstops.engine.engine;
  options.progress = [&](double f) {
    InterruptScope::throw_if_interrupted();
    bar.update(f);
  };
  if (!backstops.note.empty()) fmt::print(stderr, "cotrack: note: {}\n", backstops.note);
  options.max_steps = backstops.max_steps;

  // --mcap: the same samples as the fleet's topics, renamed into place with the other outputs.
  std::optional<runtime::RunRecording> mcap;
  if (!args.mcap.empty()) mcap.emplace(scenario, staged_output_path(args.mcap, staged));

  RunReport report_of_run(scenario, args.lyapunov);
  std::optional<LyapunovCsv> lyapunov;
  if (args.lyapunov) lyapunov.emplace(report_of_run, staged.staging());

  // Up front, once the outputs can be written: a leader faster than the robots' wheels can
  // follow (a warning, not an error).
  const std::optional<LeaderDemand>& demand = report_of_run.demand();
  if (demand) fmt::print(stderr, "cotrack: {}\n", leader_demand_warning(*demand));

  // A divergence is the run's outcome: what was computed up to it is a result too, and kept.
  const RunStream result = stream_run(scenario, [&](const Sample& s) {
    writer.add(s);
    if (mcap) mcap->add(s);
    if (const std::optional<analysis::LyapunovRow> row = report_of_run.add(s); row && lyapunov) lyapunov->add(*row);
  }, options);
  const bool diverged = result.outcome.diverged;
  const SimulationReport& report = result.network;
  bar.finish();
  writer.close();
  if (lyapunov) lyapunov->close();
  if (mcap) mcap->close();
  if (args.lyapunov && !report_of_run.lyapunov_available())
    fmt::print(stderr, "cotrack: --lyapunov: not available: {}\n", report_of_run.lyapunov_reason());
  const nlohmann::ordered_json summary = report_of_run.summary(result);
  const std::vector<RobotDriveSummary> drives = report_of_run.drives();
  const BodiesSummary body_summary = report_of_run.bodies();
  write_json(staged.file("summary.json"), summary);
  staged.commit();
  print_summary(scenario, summary, folder);
  if (result.engine.engine == Engine::fleet) {
    fmt::print("  engine: fleet (exact for this scenario; --engine general runs the general simulator)\n");
    if (const std::string note = fleet_turn_note(result.fleet_max_turn_rad); !note.empty())
      fmt::print(stderr, "cotrack: note: {}\n", note);
  }
  const analysis::Assumption2 a2 = analysis::assumption2(scenario);
  if (!a2.pe.pass && a2.omega_bar.pass == false && a2.pe.value == 0.0)
    fmt::print("  note: the leader does not turn (omega0 = 0: Assumption 2's persistent excitation fails, "
               "mu = 0); without it the lateral error need not converge, and the paper's certificates do "
               "not apply\n");
  else if (!a2.pe.pass)
    fmt::print("  note: the leader's omega0 is not persistently exciting on [0, t_final] (Assumption 2: {}); "
               "without it the lateral error need not converge\n", a2.pe.note);
  fmt::print("{}", network_block(scenario, report));
  if (scenario.any_drive()) fmt::print("{}", drive_block(drives));
  fmt::print("{}", bodies_block(body_summary));
  if (report_of_run.checks()) {
    const analysis::LyapunovChecks& c = *report_of_run.checks();
    fmt::print("Lyapunov checks along the run (lyapunov.csv; tolerance relative 1e-9):\n");
    print_claim("Ω non-increasing (der-omega)", c.omega_nonincreasing);
    print_claim("V0(t_k+1) ≤ ϱ² V0(t_k) (sp-rho)", c.v0_contraction);
    print_claim("‖x̄,ȳ,θ̄‖ ≤ M0 e^(−C3 t) (eq-Kexp)", c.kexp_bound);
    if (c.violations() > 0) fmt::print("  *** {} VIOLATIONS ***\n", c.violations());
  }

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
      "  cotrack run my.yaml --out results/my --set controller.period=0.1 --plot\n"
      "  cotrack run big.yaml --engine general          # the general simulator, whatever the scenario");
  add_scenario_options(cmd, args->scenario);
  cmd->add_option("--out", args->out, "Output folder (default: cotrack-out/<scenario name>)");
  cmd->add_flag("--lyapunov", args->lyapunov,
                "Also write lyapunov.csv (V0, V1, W1, W3, Ω, the norm and the K-exponential "
                "envelope) and check the paper's claims along the run");
  cmd->add_option("--engine", args->engine,
                  "auto (default): the fleet engine where it is exact (a sampled law, a static graph, no "
                  "trigger, drive, compensation or clocks, no network delay or loss, every output time a "
                  "sampling instant), else the general simulator; general; fleet (exit 2 naming the key if "
                  "it cannot run the scenario exactly). docs/outputs.md")
      ->type_name("auto|general|fleet");
  cmd->add_option("--mcap", args->mcap,
                  "Also write the run as the fleet's ROS 2 topics at its output times in an MCAP file, for\n"
                  "Foxglove or `ros2 bag`: each robot's odometry (REP 105: in its odom frame, placed in the\n"
                  "world by /tf_static), cmd_vel and broadcasts as the scenario's runtime.ros binds them,\n"
                  "the leader, /tf (docs/recording.md)")
      ->type_name("FILE");
  cmd->add_flag("--force", args->force,
                "Run even above the limits on output size and work (docs/reliability.md)");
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
