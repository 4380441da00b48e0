// `cotrack monitor`: a running fleet's formation errors, sampling and message ages, with alarms
// (runtime/fleet_monitor.hpp computes, runtime/monitor_process.hpp listens; docs/runtime.md).

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "cotrack/error.hpp"
#include "cotrack/io/run_writer.hpp"
#include "cotrack/runtime/domain.hpp"
#include "cotrack/runtime/fleet_monitor.hpp"
#include "cotrack/runtime/monitor_process.hpp"
#include "cotrack/runtime/monitor_report.hpp"
#include "cotrack/runtime/monitor_rules.hpp"
#include "cotrack/runtime/ros_graph.hpp"
#include "cotrack/runtime/security/policy.hpp"
#include "dds_args.hpp"

namespace cotrack::cli {
namespace {

struct MonitorArgs {
  ScenarioArgs scenario;
  DdsArgs dds;
  bool sim_time = false;
  double duration = std::numeric_limits<double>::quiet_NaN();
  double wait = 30.0;
  double quiet_after = 5.0;
  double sampling_tolerance = std::numeric_limits<double>::quiet_NaN();
  double error_limit = std::numeric_limits<double>::quiet_NaN();
  std::string report, events, fail_on;
  std::string analysis, cmd_vel = "twist";
  std::vector<std::string> robustness;
  double twin_limit = std::numeric_limits<double>::quiet_NaN();
  bool no_twin = false;
  double loss = 0.0;
  std::uint64_t seed = 0;
};

std::vector<std::string> parse_fail_on(const std::string& text) {
  std::vector<std::string> rules;
  if (text.empty()) return rules;
  std::stringstream in(text);
  for (std::string r; std::getline(in, r, ',');) {
    if (!runtime::is_monitor_rule(r)) {
      std::string names;
      for (const char* k : runtime::kMonitorRules) names += (names.empty() ? "" : ", ") + std::string(k);
      throw InputError({"--fail-on", 0, ""}, fmt::format("unknown rule '{}'; expected a list of {}", r, names));
    }
    rules.push_back(r);
  }
  return rules;
}

void positive(double v, const char* option, bool zero_ok = false) {
  if (std::isnan(v)) return;
  if (!std::isfinite(v) || v < 0 || (!zero_ok && v == 0))
    throw InputError({option, 0, ""}, zero_ok ? "expected a number >= 0" : "expected a number > 0");
}

int run(const MonitorArgs& a) {
  const Scenario scenario = load_scenario(a.scenario);
  const std::vector<std::string> fail_on = parse_fail_on(a.fail_on);
  positive(a.duration, "--duration");
  positive(a.wait, "--wait");
  positive(a.quiet_after, "--quiet-after");
  positive(a.sampling_tolerance, "--sampling-tolerance", true);
  positive(a.error_limit, "--error-limit");
  runtime::MonitorLimits limits = runtime::MonitorLimits::of(scenario);
  if (!std::isnan(a.sampling_tolerance)) limits.sampling_tolerance_s = a.sampling_tolerance;
  if (!std::isnan(a.error_limit)) limits.error_limit = a.error_limit;
  positive(a.twin_limit, "--twin-limit");
  runtime::TheoryOptions theory;
  if (!a.analysis.empty()) theory.empirical_limit_s = runtime::empirical_limit_of_analysis(a.analysis);
  for (const std::string& f : a.robustness) runtime::read_breaking_point(f, theory);
  if (!std::isnan(a.twin_limit)) theory.twin_limit = a.twin_limit;
  theory.twin = !a.no_twin;
  if (!(a.loss >= 0 && a.loss <= 1)) throw InputError({"--loss", 0, ""}, "expected a probability in [0, 1]");
  if (a.loss > 0) theory.fleet_loss = runtime::TheoryOptions::FleetLoss{a.loss, a.seed};
  runtime::MonitorOptions o;
  o.domain = runtime::resolve_domain_id(a.dds.domain);
  o.ros_distro = a.dds.ros_distro;
  (void)runtime::parse_ros_distro(a.dds.ros_distro);
  o.robot_prefix = a.dds.robot_prefix;
  o.cmd_vel = runtime::parse_cmd_vel_type(a.cmd_vel);
  (void)runtime::TopicNames(a.dds.robot_prefix);
  o.sim_time = a.sim_time;
  if (!std::isnan(a.duration)) o.duration_s = a.duration;
  o.wait_s = a.wait;
  o.clock_timeout_s = a.quiet_after;
  o.security = participant_security(a.dds, runtime::security::kMonitorEnclave, "cotrack monitor");

  // Written under a temporary name, renamed at the end: a failed run leaves neither file.
  std::optional<TextFile> events;
  if (!a.events.empty()) events.emplace(a.events);
  runtime::FleetMonitor monitor(scenario, limits, theory);
  std::set<std::string> fired;
  auto on_event = [&](const runtime::MonitorEvent& e) {
    fired.insert(e.rule);
    if (!e.detail.empty() && e.rule != "foreign")  // the claim broken (lyapunov): both sides, and which
      fmt::print(stderr, "cotrack monitor: t = {:.3f} s: {} {}{}: {:.6g} > {:.6g}: {}\n", e.t_s, e.rule,
                 e.robot == 0 ? "leader" : "robot ", e.robot == 0 ? std::string() : std::to_string(e.robot), e.value,
                 e.limit, e.detail);
    else if (!e.detail.empty())
      fmt::print(stderr, "cotrack monitor: t = {:.3f} s: {} {}{}: {}\n", e.t_s, e.rule, e.robot == 0 ? "leader" : "robot ",
                 e.robot == 0 ? std::string() : std::to_string(e.robot), e.detail);
    else
      fmt::print(stderr, "cotrack monitor: t = {:.3f} s: {} {}{}: {:.6g} > {:.6g}\n", e.t_s, e.rule,
                 e.robot == 0 ? "leader" : "robot ", e.robot == 0 ? std::string() : std::to_string(e.robot), e.value,
                 e.limit);
    std::fflush(stderr);
    if (events) events->write(runtime::to_json(e).dump() + "\n");
  };
  auto info = [](const std::string& line) {
    fmt::print("{}\n", line);
    std::fflush(stdout);
  };
  fmt::print("cotrack monitor: {} on DDS domain {}, {} clock; T0 = {} s, stale after {} s, sampling tolerance {} s, "
             "error limit {}\n",
             scenario.name, o.domain, a.sim_time ? "sim (rt/clock)" : "system", limits.period_s, limits.stale_after_s,
             limits.sampling_tolerance_s, limits.error_limit);
  {
    const auto lim = monitor.theory().sampling_limit_s();
    const runtime::MonitorTheory& th = monitor.theory();
    fmt::print("cotrack monitor: sampling limit {} ({}); delay breaking point {}; loss breaking point {}; lyapunov {}; "
               "twin {}\n",
               lim ? fmt::format("{:.6g} s", *lim) : std::string("none"),
               theory.empirical_limit_s ? "empirical, --analysis" : "theta limit",
               theory.delay_breaking_point_s ? fmt::format("{:g} s", *theory.delay_breaking_point_s)
                                             : std::string("none (ages reported)"),
               theory.loss_breaking_point ? fmt::format("{:g}", *theory.loss_breaking_point) : std::string("none"),
               th.lyapunov_applies() ? std::string("checked") : "not applicable (" + th.lyapunov_why_not() + ")",
               !theory.twin        ? std::string("off")
               : theory.fleet_loss ? fmt::format("running alongside, losing {:g} of what each node receives (seed {})",
                                                 theory.fleet_loss->probability, theory.fleet_loss->seed)
                                   : std::string("running alongside"));
  }
  std::fflush(stdout);
  if (!o.security.properties.empty()) info("cotrack monitor: secured as " + o.security.enclave);
  const runtime::MonitorOutcome outcome = runtime::run_monitor(scenario, o, monitor, on_event, info);
  if (outcome.end == runtime::MonitorOutcome::End::never_came) {
    fmt::print(stderr, "cotrack monitor: no fleet after {} s on domain {}: {}; nothing written\n", a.wait, o.domain,
               outcome.missing);
    return 1;
  }
  bool failed = false;
  for (const std::string& r : fail_on) failed = failed || fired.count(r) > 0;
  if (events) events->close();
  if (!a.report.empty()) write_json(a.report, runtime::monitor_report_json(scenario, a.sim_time, monitor, outcome, fail_on, failed));
  const auto& last = monitor.last();
  fmt::print("cotrack monitor: {} samples ({}); {} alarm(s); E = {} at t = {} s\n", monitor.samples(),
             runtime::end_name(outcome.end), monitor.events().size(),
             last ? fmt::format("{:.4g}", last->max_error) : std::string("-"),
             last ? fmt::format("{:.3f}", last->t) : std::string("-"));
  return failed ? 1 : 0;
}

}  // namespace

Action add_monitor_command(CLI::App& app) {
  auto args = std::make_shared<MonitorArgs>();
  CLI::App* cmd = app.add_subcommand(
      "monitor",
      "Watches a running fleet (cotrack launch, or any fleet on the scenario's topics): at every\n"
      "t_k = k·T0 the formation errors and E(t) as `cotrack run` computes them, each sender's\n"
      "sampling instants from its broadcasts' stamps against T0, and the age of its messages;\n"
      "alarms as events (foreign: a writer on a robot's cmd_vel or broadcast that is not its own\n"
      "node, docs/security.md). Also the paper's hypotheses: its Lyapunov functions (as run --lyapunov),\n"
      "the intervals against the theta-limit or analyze's empirical limit (--analysis), loss\n"
      "against a robustness study's breaking point (--robustness), omega0's persistent excitation\n"
      "against Assumption 2's mu, wheel saturation and close approaches (a drive, a safety radius),\n"
      "the age of each sender's messages against a delay study's breaking point (--robustness),\n"
      "the claims the Lyapunov functions certify where they apply (V0 contracting by rho^2 per sample\n"
      "for the sampled law with T0 < T1*), and a digital twin: the in-process run of the scenario,\n"
      "its E(t) against the observed (with the nodes' seeded --loss when given).\n"
      "Rules: stale, sampling, age, loss, lyapunov, pe, saturation, approach, twin, error, foreign\n"
      "(docs/runtime.md).\n"
      "Waits for a fleet that has not started yet; runs until --duration, SIGINT/SIGTERM or the\n"
      "fleet goes quiet.\n\n"
      "Examples:\n"
      "  cotrack monitor scenarios/paper.yaml --domain 7 --events events.jsonl --report monitor.json\n"
      "  cotrack monitor --sim-time --duration 10 --fail-on stale,error\n"
      "  cotrack analyze --json a.json && cotrack monitor --analysis a.json \\\n"
      "      --robustness docs/robustness/loss.csv --robustness docs/robustness/delay.csv \\\n"
      "      --fail-on sampling,age,loss,twin\n"
      "  cotrack monitor --sim-time --set controller.period=0.02 --fail-on lyapunov   # T0 < T1*: (sp-rho) applies\n"
      "  cotrack monitor --sim-time --loss 0.3 --seed 7   # the fleet of cotrack launch --loss 0.3 --seed 7\n"
      "  ROS_SECURITY_ENABLE=true ROS_SECURITY_KEYSTORE=keys cotrack monitor --ros-args --enclave /cotrack/monitor");
  add_scenario_options(cmd, args->scenario);
  cmd->add_flag("--sim-time", args->sim_time, "Follow rt/clock (as ROS 2's use_sim_time) instead of the system clock");
  cmd->add_option("--duration", args->duration,
                  "Stop once the fleet's clock passes S seconds since its origin (default: until stopped)")
      ->type_name("S");
  cmd->add_option("--wait", args->wait,
                  "Wait at most S wall seconds for the fleet (the leader's origin, /clock under --sim-time, every\n"
                  "node's odometry); exit 1 naming what never came (default 30)")
      ->type_name("S");
  cmd->add_option("--quiet-after", args->quiet_after,
                  "End once no odometry arrived for S wall seconds after the fleet was heard (default 5)")
      ->type_name("S");
  cmd->add_option("--sampling-tolerance", args->sampling_tolerance,
                  "Rule sampling: |interval between consecutive broadcasts - T0| allowed (default runtime.gather,\n"
                  "T0/10)")
      ->type_name("S");
  cmd->add_option("--error-limit", args->error_limit,
                  "Rule error: E(t) allowed (default simulation.divergence_bound)")
      ->type_name("E");
  cmd->add_option("--events", args->events, "Write each alarm as a JSON line (t_s, robot, rule, value, limit)")
      ->type_name("FILE");
  cmd->add_option("--report", args->report,
                  "Write a summary (samples, per-robot counts and jitter, per-edge ages, alarms per rule, E at\n"
                  "the end) to this JSON file")
      ->type_name("FILE");
  cmd->add_option("--fail-on", args->fail_on,
                  "Exit 1 if an alarm of one of these rules fired (comma-separated: stale, sampling, age,\n"
                  "loss, lyapunov, pe, saturation, approach, twin, error, foreign)")
      ->type_name("RULE,...");
  cmd->add_option("--analysis", args->analysis,
                  "Rule sampling: also an interval above analyze's empirical limit, read from this\n"
                  "`cotrack analyze --json` file (default: the theta-limit, computed as analyze does)")
      ->type_name("FILE");
  cmd->add_option("--robustness", args->robustness,
                  "A `cotrack sweep` CSV of a robustness study (docs/robustness.md) with a network.loss or\n"
                  "network.delay column: its breaking point (first value whose median final_error > 0.1 m)\n"
                  "is the limit of rule loss (loss) or of rule age (delay: a broadcast older on arrival).\n"
                  "Repeatable")
      ->type_name("FILE");
  cmd->add_option("--twin-limit", args->twin_limit,
                  "Rule twin: |E observed - E of the in-process run| allowed (default: a tenth of what data\n"
                  "one sample old costs, the twin run again with network.delay = T0)")
      ->type_name("E");
  cmd->add_flag("--no-twin", args->no_twin, "Do not run the digital twin (no rule twin)");
  cmd->add_option("--loss", args->loss,
                  "The fleet's nodes drop this fraction of the broadcasts they receive, seeded (as `cotrack\n"
                  "launch --loss P --seed S`): the twin runs with network.loss = P, seed = S and so loses the\n"
                  "same messages (default 0: the scenario's own network section)")
      ->type_name("P");
  cmd->add_option("--seed", args->seed, "Seed of --loss, the launch's --seed (default 0)")->type_name("S");
  cmd->add_option("--cmd-vel", args->cmd_vel,
                  "cmd_vel's shape, twist (default) or twist-stamped: read for rule saturation when a robot\n"
                  "has a drive; the monitor also watches who writes on each robot's cmd_vel (rule foreign)")
      ->type_name("TYPE");
  add_dds_options(cmd, args->dds);
  cmd->footer(std::string(kDdsFooter) +
              "\nmonitor: 1 also when a --fail-on rule fired or the fleet never came (nothing written then).");
  return [args] { return run(*args); };
}

}  // namespace cotrack::cli
