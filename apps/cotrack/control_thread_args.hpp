#pragma once
// The options of the threads that keep a process's due instants (runtime/control_threads.hpp),
// shared by the processes that have them (node, leader) and by launch, which passes them on.

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <string>
#include <vector>

#include "cotrack/runtime/control_threads.hpp"

namespace cotrack::cli {

struct ControlThreadArgs {
  int rt_priority = 0;
  int threads = 0;  // 0: the default (two on two cores or more)
  double sched_slice = runtime::ControlThreadOptions{}.sched_slice_s;

  /// The options, each checked: InputError naming the option otherwise.
  runtime::ControlThreadOptions options() const {
    runtime::check_rt_priority(rt_priority);
    runtime::check_control_threads(threads);
    runtime::check_sched_slice(sched_slice);
    return {threads, rt_priority, sched_slice};
  }
  /// The same options on a child's command line.
  std::vector<std::string> argv() const {
    return {"--rt-priority", std::to_string(rt_priority), "--control-threads", std::to_string(threads),
            "--sched-slice", fmt::format("{}", sched_slice)};
  }
};

/// `whose`: whose control threads, "" for the process's own (`cotrack node`, `cotrack leader`)
/// or e.g. "each node's and the leader's " (`cotrack launch`); `work`: what the first thread to
/// wake takes ("the sample", "the instant").
inline void add_control_thread_options(CLI::App* cmd, ControlThreadArgs& a, const std::string& whose,
                                       const std::string& work) {
  const std::string the = whose.empty() ? "the " : whose;
  cmd->add_option("--rt-priority", a.rt_priority,
                  fmt::format("Run {}control threads under SCHED_FIFO at this priority (1..99) where\n"
                              "permitted (root, CAP_SYS_NICE or RLIMIT_RTPRIO); refused, it says so and runs\n"
                              "on (default 0: the normal scheduler)",
                              the))
      ->type_name("P");
  cmd->add_option("--control-threads", a.threads,
                  fmt::format("How many control threads ({}one per core at most): each sleeps to every due\n"
                              "instant and the first to run takes {} (default 0: two where the process may\n"
                              "use two cores; 1: a single thread; under --sim-time always one). A virtual\n"
                              "machine can take one vCPU away for ms (docs/runtime.md, \"Jitter\")",
                              whose.empty() ? "" : whose.substr(0, whose.size() - 1) + ", ", work))
      ->type_name("N");
  cmd->add_option("--sched-slice", a.sched_slice,
                  fmt::format("The time slice {}control threads ask of the normal scheduler (Linux >= 6.12,\n"
                              "no privilege needed): woken, a thread preempts a task with a longer one at once\n"
                              "(default 0.0001 s, the kernel's shortest; 0: the kernel's default, 1.4 ms on 2 cores)",
                              the))
      ->type_name("S");
}

}  // namespace cotrack::cli
