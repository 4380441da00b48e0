#pragma once
// `cotrack launch` carried out: a LaunchPlan (runtime/launch_plan.hpp) started, supervised,
// recorded and written as the outputs of `cotrack run`.
//
// 1. Start-up by readiness. The plant and the node processes start first. The launch waits —
//    on DDS, woken by what it waits for, never sleeping — until each is ready: the plant (or,
//    with --no-plant, the bases) when the launch's recorder has matched every robot's
//    odometry; a node process when each robot it hosts has announced itself on
//    rt/<prefix>I/cotrack/started (runtime/node_process.hpp). Then the leader starts, and is
//    ready once it announces the origin. Each wait is bounded (ready_wait_s of wall time); a
//    process that is not ready by then, or exits meanwhile, ends the launch with one message
//    naming it, every process stopped, nothing written.
// 2. The run: the odometry recorded (runtime/odometry_recorder.hpp) until the fleet's clock
//    passes the duration or stands still for clock_timeout_s; the planned faults injected.
//    With mcap_path, every topic is recorded too, from before the first process starts
//    (runtime/mcap_recorder.hpp; the plant is ready once that recorder hears its odometry).
// 3. The outputs: trajectory.csv and errors.csv at the scenario's output times that the
//    odometry of every node covers, the in-process simulation of the same scenario at those
//    times (the deviation), and summary.json with its "launch" object
//    (runtime/launch_report.hpp), all staged and committed at once.
//
// It stops every process it started on exit, on Ctrl-C and when any of them fails
// (runtime/supervisor.hpp: by pid, bounded waits, PR_SET_PDEATHSIG for the case it dies).

#include <filesystem>
#include <functional>
#include <string>

#include "cotrack/runtime/launch_plan.hpp"
#include "cotrack/sim/scenario.hpp"

namespace cotrack::runtime {

/// Where the launch's lines go: progress (stdout in the CLI) and failures (stderr).
struct LaunchConsole {
  std::function<void(const std::string&)> info;
  std::function<void(const std::string&)> error;
};

/// Plans (plan_launch), starts `executable` (the cotrack binary) per the plan — after `adjust`,
/// if given, has edited the plan — and writes the outputs into `out`. Returns the exit
/// status: 0 written, 1 a process failed or no output time was covered (nothing written).
/// InputError (before anything starts) for options that cannot work.
int run_launch(const Scenario& scenario, const LaunchOptions& options, const std::filesystem::path& out,
               const std::string& executable, const LaunchConsole& console,
               const std::function<void(LaunchPlan&)>& adjust = {});

}  // namespace cotrack::runtime
