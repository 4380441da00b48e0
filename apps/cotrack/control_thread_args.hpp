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

/// `whose`: whose threads these are in the help ("the control thread", "each node's control
/// threads", …); `what`: what the first thread to wake takes ("the sample", "the broadcast").
inline void add_control_thread_options(CLI::App* cmd, ControlThreadArgs& a, const std::string& whose,
                                       const std::string& what) {
  cmd->add_option("--rt-priority", a.rt_priority,
                  fmt::format("Run {} under SCHED_FIFO at this priority (1..99) where permitted (root,\n"
                              "CAP_SYS_NICE or RLIMIT_RTPRIO); refused, it says so and runs on (default 0:\n"
                              "the normal scheduler)",
                              whose))
      ->type_name("P");
  cmd->add_option("--control-threads", a.threads,
                  fmt::format("Threads for {} that wake at each due instant, one per core; the first to run\n"
                              "takes {} (default 0: two where the process may use two cores; 1: a single\n"
                              "thread; under --sim-time always one). A virtual machine can take one vCPU\n"
                              "away for ms (docs/runtime.md, \"Jitter\")",
                              whose, what))
      ->type_name("N");
  cmd->add_option("--sched-slice", a.sched_slice,
                  fmt::format("The time slice {} ask(s) of the normal scheduler (Linux >= 6.12, no\n"
                              "privilege needed): woken, it preempts a task with a longer one at once\n"
                              "(default 0.0001 s, the kernel's shortest; 0: the kernel's default, 1.4 ms on 2 cores)",
                              whose))
      ->type_name("S");
}

}  // namespace cotrack::cli
