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
#include "cotrack/io/body_report.hpp"
#include "cotrack/io/network_report.hpp"
#include "cotrack/io/run_writer.hpp"
#include "cotrack/io/staged_directory.hpp"
#include "cotrack/sim/closed_loop.hpp"
#include "cotrack/sim/run.hpp"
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
};

/// What `cotrack run` will cost, from the scenario alone (docs/reliability.md).
struct RunEstimate {
  double outputs = 0;        ///< output times
  double rows = 0;           ///< CSV rows of trajectory.csv and errors.csv
  double bytes = 0;          ///< their size (about 102 and 137 bytes a row on the paper's example)
  double robot_samples = 0;  ///< robots × (sampling intervals, or the continuous law's steps)
  const char* work_key = "controller.period";
};

RunEstimate estimate_run(const Scenario& s) {
  RunEstimate e;
  const double n = s.num_robots();
  const double t_final = s.simulation.t_final_s;
  e.outputs = std::floor(t_final / s.simulation.output_period_s) + 2;
  e.rows = e.outputs * (2 * n + 1);
  e.bytes = e.outputs * ((n + 1) * 105 + n * 140);
  if (s.controller.law == Law::continuous) {
    // Dormand–Prince is stable for h·|λ| below about 3.3; |λ(k H)| <= k · 2 max row sum of H
    // (Gershgorin), k the larger gain: the stiffest mode sets the step.
    double row = 0;
    const Eigen::MatrixXd H = s.graph.H();
    for (Eigen::Index i = 0; i < H.rows(); ++i) row = std::max(row, H.row(i).cwiseAbs().sum());
    const double k = std::max(s.controller.gains.kv, s.controller.gains.komega);
    e.work_key = s.controller.gains.komega >= s.controller.gains.kv ? "controller.komega" : "controller.kv";
    e.robot_samples = n * std::max(e.outputs, t_final * k * row / 3.3);
  } else {
    e.robot_samples = n * std::max(e.outputs, t_final / s.controller.period_s);
    if (e.outputs > t_final / s.controller.period_s) e.work_key = "simulation.output_period";
  }
  return e;
}

/// lyapunov.csv and the checks of the paper's claims along the run (--lyapunov).
class LyapunovOutput {
 public:
  LyapunovOutput(const Scenario& s, const std::filesystem::path& folder)
      : analysis_(analysis::analyze_scenario(s, no_empirical())) {
    if (!analysis_.constants) {
      for (const std::string& u : analysis_.unavailable) reason_ += (reason_.empty() ? "" : "; ") + u;
      return;
    }
    monitor_.emplace(s, analysis_);
    csv_.emplace(folder / "lyapunov.csv");
    csv_->write("t,V0,V1,W1,W3,Omega,norm,kexp_bound\n");
  }
  void add(const Sample& sample) {
    if (!monitor_) return;
    const analysis::LyapunovRow r = monitor_->add(sample);
    csv_->write(fmt::format("{},{},{},{},{},{},{},{}\n", r.t, r.V0, r.V1, r.W1, r.W3, r.Omega,
                            r.norm, r.kexp_bound));
  }
  /// Closes the CSV and adds the checks to the summary; returns the number of violations.
  std::size_t finish(nlohmann::ordered_json& summary) {
    if (!monitor_) {
      summary["lyapunov"] = {{"available", false}, {"reason", reason_}};
      summary["violations"] = 0;
      fmt::print(stderr, "cotrack: --lyapunov: not available: {}\n", reason_);
      return 0;
    }
    csv_->close();
    nlohmann::ordered_json j = lyapunov_checks_json(monitor_->checks());
    j["available"] = true;
    summary["lyapunov"] = j;
    summary["violations"] = monitor_->checks().violations();
    return monitor_->checks().violations();
  }
  const analysis::LyapunovChecks* checks() const { return monitor_ ? &monitor_->checks() : nullptr; }

 private:
  static analysis::AnalyzeOptions no_empirical() {
    analysis::AnalyzeOptions o;
    o.empirical_limit = false;
    return o;
  }
  analysis::ScenarioAnalysis analysis_;
  std::optional<analysis::LyapunovMonitor> monitor_;
  std::optional<TextFile> csv_;
  std::string reason_;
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

void print_summary(const nlohmann::ordered_json& s, const std::filesystem::path& folder) {
  if (s.contains("kanayama"))
    fmt::print("{} — {} law, kx = {}, ky = {}, kθ = {}", s["scenario"].get<std::string>(),
               s["law"].get<std::string>(), s["kanayama"]["kx"].get<double>(), s["kanayama"]["ky"].get<double>(),
               s["kanayama"]["ktheta"].get<double>());
  else
    fmt::print("{} — {} law, kv = {}, kω = {}", s["scenario"].get<std::string>(),
               s["law"].get<std::string>(), s["kv"].get<double>(), s["komega"].get<double>());
  if (s["law"] != "continuous" && s["law"] != "kanayama") fmt::print(", T0 = {} s", s["period_s"].get<double>());
  fmt::print(", {} robots, t_final = {} s\n", s["num_robots"].get<int>(),
             s["t_final_s"].get<double>());
  if (s["diverged"].get<bool>())
    fmt::print("  DIVERGED: {}\n", s["diverged_reason"].get<std::string>());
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
  refuse_continuous_with_imperfections(scenario);
  // The engine (sim/run.hpp): --engine fleet on a scenario it cannot run exactly is refused
  // here, naming the key, before anything is written.
  const EngineChoice engine = choose_engine(scenario, *requested);
  // --lyapunov checks the paper's claims (Theorems 1-3), which are about its own periodic law.
  if (args.lyapunov && is_kanayama(scenario.controller.law))
    throw InputError({scenario.source, 0, "controller.law"},
                     "--lyapunov checks the paper's claims about its own laws; Kanayama's law has no such claims here");
  if (args.lyapunov && !scenario.controller.trigger.periodic())
    throw InputError({scenario.source, 0, "controller.trigger"},
                     "--lyapunov checks the paper's claims about periodic sampling; remove controller.trigger");
  // The cost, before anything is started or written.
  const RunEstimate cost = estimate_run(scenario);
  refuse_bytes_above(cost.bytes, Limits::max_output_bytes,
               fmt::format("cotrack run would write {} rows (about {}) to trajectory.csv and errors.csv",
                           human_count(cost.rows), human_bytes(cost.bytes)),
               scenario.source, "simulation.output_period",
               "raise simulation.output_period or lower simulation.t_final", args.force);
  refuse_above(cost.robot_samples, Limits::max_run_robot_samples,
               fmt::format("cotrack run would simulate {} robot-samples ({} robots; at 1-2 µs each, about {:.2g} s)",
                           human_count(cost.robot_samples), scenario.num_robots(), cost.robot_samples * 1.5e-6),
               scenario.source, cost.work_key,
               std::string("change ") + cost.work_key + ", lower simulation.t_final, or use cotrack fleet",
               args.force);
  check_leader_turn(scenario, args.force);
  if (cost.robot_samples > 1e7 || cost.bytes > 1e9)
    fmt::print(stderr, "cotrack: run: about {} robot-samples (~{:.2g} s) and {} rows ({}) of CSV\n",
               human_count(cost.robot_samples), cost.robot_samples * 1.5e-6, human_count(cost.rows),
               human_bytes(cost.bytes));
  const std::filesystem::path folder =
      args.out.empty() ? std::filesystem::path("cotrack-out") / scenario.name
                       : std::filesystem::path(args.out);

  StagedDirectory staged(folder);  // fails early (exit 2) if the folder cannot be written
  RunWriter writer(scenario, staged.staging());
  RunMetrics metrics;
  DriveMetrics drive = DriveMetrics::of(scenario);
  BodyMetrics bodies(scenario.bodies, scenario.num_robots());
  const bool any_drive = scenario.any_drive();
  ProgressBar bar("simulating " + scenario.name);
  InterruptScope interrupt;  // Ctrl-C: stop at the next progress report, remove the staging folder
  RunOptions options;
  options.engine = engine.engine;
  options.progress = [&](double f) {
    InterruptScope::throw_if_interrupted();
    bar.update(f);
  };
  if (scenario.controller.law != Law::continuous && scenario.num_robots() <= 300) {
    // (Up to 300 robots: the θ-limit is a dense eigen-decomposition, O(N³), 0.1 s at 300.)
    // Beyond the θ-limit the heading errors grow geometrically (ρ(I − kω T0 H) > 1), every
    // interval turning the robots faster and costing more steps: the run stops, as diverged,
    // once a state component passes 1e6 (a heading of 1e6 rad), instead of running on for hours.
    double limit = HUGE_VAL;
    try {
      limit = analysis::theta_limit(scenario.graph.H(), scenario.controller.gains.komega);
    } catch (const std::domain_error&) {  // no spanning tree (the loader refuses that already)
    }
    if (scenario.controller.period_s >= limit) {
      options.max_abs_state = 1e6;
      fmt::print(stderr,
                 "cotrack: note: controller.period T0 = {} s is beyond the heading limit {:.3g} s "
                 "(rho(I - komega T0 H) >= 1 for komega = {}): the headings diverge; the run stops once a "
                 "state component passes 1e6. Lower controller.period or controller.komega to converge.\n",
                 scenario.controller.period_s, limit, scenario.controller.gains.komega);
    }
  }
  if (!args.force)  // a backstop for what the estimate cannot see (docs/reliability.md)
    options.max_steps = static_cast<std::size_t>(1e6 + 1000 * cost.robot_samples / scenario.num_robots());

  std::optional<LyapunovOutput> lyapunov;
  if (args.lyapunov) lyapunov.emplace(scenario, staged.staging());

  // Up front, once the outputs can be written: a leader faster than the robots' wheels can
  // follow (a warning, not an error).
  const std::optional<LeaderDemand> demand = leader_demand(scenario);
  if (demand) fmt::print(stderr, "cotrack: {}\n", leader_demand_warning(*demand));

  // A divergence is the run's outcome: what was computed up to it is a result too, and kept.
  const RunStream result = stream_run(scenario, [&](const Sample& s) {
    writer.add(s);
    metrics.add(s.t, s.shifted_poses);
    if (any_drive) drive.add(s.t, s.commanded);
    if (scenario.bodies.any()) bodies.add(s.t, s.poses);
    if (lyapunov) lyapunov->add(s);
  }, options);
  const bool diverged = result.outcome.diverged;
  const std::string& reason = result.outcome.message;
  const SimulationReport& report = result.network;
  bar.finish();
  writer.close();
  nlohmann::ordered_json summary =
      summary_json(scenario, metrics.summary(),
                   {.engine = "simulator", .num_robots = scenario.num_robots(), .diverged = diverged,
                    .diverged_reason = reason, .per_robot = true});
  if (lyapunov) lyapunov->finish(summary);
  summary["network"] = network_json(scenario, report);
  if (result.engine.engine == Engine::fleet) {
    // `engine` names the schema of a `cotrack run` summary; which engine computed it is said
    // here, only when it was the fleet engine (a general run's file is as it always was).
    summary["run_engine"] = "fleet";
    summary["max_turn_per_interval"] = result.fleet_max_turn_rad;
  }
  const std::vector<RobotDriveSummary> drives = drive.summary();
  const BodiesSummary body_summary = bodies.summary();
  if (any_drive) summary["drive"] = drive_json(scenario, drives, demand);
  if (scenario.bodies.any()) summary["bodies"] = bodies_json(body_summary);
  write_json(staged.file("summary.json"), summary);
  staged.commit();
  print_summary(summary, folder);
  if (result.engine.engine == Engine::fleet) {
    fmt::print("  engine: fleet (exact for this scenario; --engine general runs the general simulator)\n");
    if (result.fleet_max_turn_rad > 0.5)
      fmt::print(stderr,
                 "cotrack: note: a robot turned by {:.2g} rad against the leader within one sampling interval; "
                 "above about 0.5 rad the fleet engine's quadrature is no longer at rounding level (about 1e-9 "
                 "at 1.5 rad). --engine general integrates at the scenario's tolerances.\n",
                 result.fleet_max_turn_rad);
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
  if (any_drive) fmt::print("{}", drive_block(drives));
  fmt::print("{}", bodies_block(body_summary));
  if (lyapunov && lyapunov->checks()) {
    const analysis::LyapunovChecks& c = *lyapunov->checks();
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
  cmd->add_option("SCENARIO", args->scenario.path, "Scenario file (YAML); see docs/scenario-format.md");
  cmd->add_option("--out", args->out, "Output folder (default: cotrack-out/<scenario name>)");
  cmd->add_option("--set", args->scenario.sets,
                  "Override a scenario key, e.g. --set controller.period=0.1 "
                  "--set leader.omega='0.8+0.4*sin(t)' (repeatable)")
      ->type_name("KEY=VALUE");
  cmd->add_flag("--lyapunov", args->lyapunov,
                "Also write lyapunov.csv (V0, V1, W1, W3, Ω, the norm and the K-exponential "
                "envelope) and check the paper's claims along the run");
  cmd->add_option("--engine", args->engine,
                  "auto (default): the fleet engine where it is exact (a sampled law, a static graph, no "
                  "trigger, drive, compensation or clocks, no network delay or loss, every output time a "
                  "sampling instant), else the general simulator; general; fleet (exit 2 naming the key if "
                  "it cannot run the scenario exactly). docs/outputs.md")
      ->type_name("auto|general|fleet");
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
