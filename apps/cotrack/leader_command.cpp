// `cotrack leader`: the virtual leader over DDS — the time origin, then its pose at each t_k.

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "commands.hpp"
#include "control_thread_args.hpp"
#include "cotrack/io/run_writer.hpp"
#include "cotrack/runtime/conversions.hpp"
#include "cotrack/runtime/domain.hpp"
#include "cotrack/runtime/ros_graph.hpp"
#include "cotrack/runtime/leader_process.hpp"
#include "cotrack/runtime/ros_bindings.hpp"
#include "cotrack/runtime/stop.hpp"
#include "cotrack/runtime/security/policy.hpp"
#include "dds_args.hpp"

namespace cotrack::cli {
namespace {

struct LeaderArgs {
  ScenarioArgs scenario;
  DdsArgs dds;
  bool sim_time = false;
  double start_delay = 1.0;
  double duration = std::numeric_limits<double>::quiet_NaN();  // NaN: not given
  double clock_wait = 30.0;
  double subscriber_wait = 0.0;
  std::uint32_t odom_readers = 0;
  ControlThreadArgs control;
  std::string report;
};

void log_refused(const std::string& line) {
  fmt::print(stderr, "cotrack leader: {}\n", line);
  std::fflush(stderr);
}

nlohmann::ordered_json report_json(const runtime::LeaderReport& r) {
  return {{"samples", r.samples},
          {"late", r.late},
          {"send_delay_p50_s", r.lateness_p50_s},
          {"send_delay_p99_s", r.lateness_p99_s},
          {"send_delay_max_s", r.worst_lateness_s},
          {"realtime", r.threads.realtime},
          {"control_threads", r.threads.threads},
          {"sched_slice_s", r.threads.sched_slice_s},
          {"odometry_ack_wait_s", r.odometry_ack_wait_s},
          {"odometry_unacknowledged", r.odometry_unacknowledged}};
}

void print_origin(const runtime::TimeOrigin& o) {
  fmt::print("cotrack leader: t = 0 at {}.{:09d} s on the {} clock (announced on {})\n", o.ns / 1'000'000'000,
             o.ns % 1'000'000'000, runtime::clock_source_name(o.source), runtime::TopicNames::origin());
  std::fflush(stdout);
}

int run(const LeaderArgs& a) {
  const Scenario scenario = load_scenario(a.scenario);
  runtime::LeaderOptions o;
  o.clock = a.sim_time ? runtime::ClockSource::sim : runtime::ClockSource::system;
  o.start_delay_s = a.start_delay;
  if (!std::isnan(a.duration)) o.duration_s = a.duration;
  o.clock_wait_s = a.clock_wait;
  o.subscriber_wait_s = a.subscriber_wait;
  o.odom_readers = a.odom_readers;
  o.control = a.control.options();
  runtime::validate(o, scenario);
  const std::uint32_t domain = runtime::resolve_domain_id(a.dds.domain);

  runtime::install_stop_handlers();
  // The scenario's runtime.ros.distro over --ros-distro, as the other processes of the fleet.
  const runtime::Participant participant(domain,
                                         runtime::fleet_distro(scenario, runtime::parse_ros_distro(a.dds.ros_distro)),
                                         participant_security(a.dds, runtime::security::kLeaderEnclave, "cotrack leader"));
  if (participant.secured()) fmt::print("cotrack leader: secured as {}\n", participant.enclave());
  fmt::print("cotrack leader: {} on DDS domain {}, T0 = {} s, {} clock; broadcasts on {}\n", scenario.name, domain,
             scenario.controller.period_s, a.sim_time ? "sim (rt/clock)" : "system",
             runtime::TopicNames::leader_broadcast());
  std::fflush(stdout);
  const runtime::LeaderReport r = runtime::run_leader(participant, scenario, o, &print_origin, &log_refused);
  if (r.subscribers_missing)
    fmt::print(stderr, "cotrack leader: went on after {} s without every subscriber it waited for\n", a.subscriber_wait);
  if (r.odometry_unacknowledged)
    fmt::print(stderr, "cotrack leader: went on at t_0 before every reader of {} had acknowledged it (0.4 s)\n",
               runtime::TopicNames::leader_odom());
  if (r.clock_missing) {
    fmt::print(stderr, "cotrack leader: no rt/clock message in {} s (is a simulator running on domain {}?)\n",
               a.clock_wait, domain);
    return 1;
  }
  if (r.clock_stalled_ns) {
    fmt::print(stderr,
               "cotrack leader: the sim clock stood still at {:.9f} s for {} s after {} samples (did the simulator "
               "stop?)\n",
               1e-9 * static_cast<double>(*r.clock_stalled_ns), a.clock_wait, r.samples);
    return 1;
  }
  if (!a.report.empty()) write_json(a.report, report_json(r));
  fmt::print("cotrack leader: stopped after {} samples; {} late by more than T0; send delay p50 {:.3g} s, p99 {:.3g} s, "
             "worst {:.3g} s ({} control thread(s))\n",
             r.samples, r.late, r.lateness_p50_s, r.lateness_p99_s, r.worst_lateness_s, r.threads.threads);
  return 0;
}

}  // namespace

Action add_leader_command(CLI::App& app) {
  auto args = std::make_shared<LeaderArgs>();
  CLI::App* cmd = app.add_subcommand(
      "leader",
      "The virtual leader over DDS. Announces the fleet's time origin t = 0 on rt/cotrack/origin\n"
      "(transient-local: late joiners get it), then at each t_k = k·T0 broadcasts the leader's\n"
      "pose (re-01) on rt/leader/cotrack/broadcast (robot_id 0, sample index k) and publishes it\n"
      "on rt/leader/odom for viewers.\n\n"
      "Examples:\n"
      "  cotrack leader scenarios/paper.yaml                  # system clock, t = 0 in 1-2 s\n"
      "  cotrack leader scenarios/paper.yaml --sim-time       # follows rt/clock\n"
      "  cotrack leader my.yaml --duration 30 --domain 7");
  add_scenario_options(cmd, args->scenario);
  cmd->add_flag("--sim-time", args->sim_time, "Follow rosgraph_msgs/Clock on rt/clock instead of the system clock");
  cmd->add_option("--start-delay", args->start_delay,
                  "t = 0 is at least S seconds after start, rounded up to a whole second of the clock\n"
                  "(default 1: time for the other processes to discover the leader)")
      ->type_name("S");
  cmd->add_option("--duration", args->duration,
                  "Stop once t passes S seconds of the fleet's clock (default: until stopped)")
      ->type_name("S");
  cmd->add_option("--subscriber-wait", args->subscriber_wait,
                  "Before fixing t = 0, wait at most S wall seconds until every robot pinned to the leader\n"
                  "has subscribed to its broadcasts (and --odom-readers to its odometry); default 0: no wait")
      ->type_name("S");
  cmd->add_option("--odom-readers", args->odom_readers,
                  "With --subscriber-wait: also wait for this many subscribers of rt/leader/odom, then send\n"
                  "the odometry of t_0 once ahead and wait until every reliable one has acknowledged it\n"
                  "(it has matched the leader on its side too)")
      ->type_name("N");
  cmd->add_option("--clock-wait", args->clock_wait,
                  "Sim time: exit 1 if no rt/clock message arrives in S seconds, or if the clock then "
                  "stands still that long (default 30)")
      ->type_name("S");
  add_control_thread_options(cmd, args->control, "", "that instant's broadcast");
  cmd->add_option("--report", args->report,
                  "Write the leader's counts and send delays (send time - t_k: p50, p99, max) to this JSON\n"
                  "file at exit")
      ->type_name("FILE");
  add_dds_options(cmd, args->dds, false);
  cmd->footer(kDdsFooter);
  return [args] { return run(*args); };
}

}  // namespace cotrack::cli
