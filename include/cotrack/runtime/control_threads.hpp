#pragma once
// The threads that keep a process's due instants on the system clock: the node hosts'
// (runtime/node_process.hpp) and the leader's (runtime/leader_process.hpp).
//
// A process whose work falls due at instants t_k runs a loop of turns: a turn does what is
// due now and says what to wait for next (an instant, a message). Its lateness at t_k is the
// time from t_k to the turn that does it. On a 2-core virtual machine three things add to it,
// each measured (docs/runtime.md, "Jitter"), and each has its remedy here:
//
//   the timer's slack      a normal thread's timer fires up to 50 µs late (the kernel's
//                          default slack): set to 1 ns (PR_SET_TIMERSLACK);
//   the running task       a woken thread waits for the running task's slice to end, up to
//                          0.7·(1 + log2 CPUs) ms = 1.4 ms on 2 cores, unless its own slice is
//                          shorter (EEVDF, Linux ≥ 6.12): it asks for sched_slice_s (0.1 ms);
//                          or SCHED_FIFO at rt_priority where permitted;
//   the vCPU taken away    the hypervisor stops a vCPU for 3–20 ms, and the thread queued on
//                          it waits with it, SCHED_FIFO or not: `threads` control threads, one
//                          pinned to each core, all sleep to the same instant; the first awake
//                          takes the turn under one lock, the others then find nothing due.
//
// What a turn does depends on the clock and the messages it takes, not on the thread that
// runs it: the process sees one turn at a time, in clock order. Only thread 0 (`first`) waits
// on DDS (a wait set, a reader); the others sleep to the same instants on their own cores.
//
// Construction is apart from computation: control_thread_count picks the number,
// run_control_threads runs them; the checks give the options' bad-input messages.

#include <cstddef>
#include <exception>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "cotrack/runtime/clock.hpp"

namespace cotrack::runtime {

struct ControlThreadOptions {
  /// Control threads that wake at each due instant, each pinned to its own core. 0: the
  /// default, two where the process may use two cores or more. Under sim time always one.
  int threads = 0;
  /// SCHED_FIFO priority (1..99) for each control thread where the system permits it (root,
  /// CAP_SYS_NICE or RLIMIT_RTPRIO); 0: the normal scheduler. Never required: refused, the
  /// process says so and runs on. Cyclone's own threads are not changed.
  int rt_priority = 0;
  /// The time slice each control thread asks for under the normal scheduler (Linux ≥ 6.12's
  /// EEVDF: a woken thread with a shorter slice than the running task's preempts it at once).
  /// 0: the kernel's default (0.7·(1 + log2 CPUs) ms: 1.4 ms on 2 cores). Ignored under SCHED_FIFO.
  double sched_slice_s = 1e-4;
};

/// What the threads got.
struct ControlThreadsReport {
  std::size_t threads = 1;    ///< the threads that took the turns
  bool realtime = false;      ///< every one ran under SCHED_FIFO (rt_priority granted)
  double sched_slice_s = 0.0; ///< the slice every one got (0: the kernel's default)
};

/// How many control threads a process runs on `cores` allowed cores: one under sim time (the
/// clock moves by messages) or on one core, else options.threads (0: two), at most one per core.
std::size_t control_thread_count(ClockSource clock, const ControlThreadOptions& options, std::size_t cores);

/// The cores this process may run on (its affinity mask), in increasing order.
std::vector<int> allowed_cores();

/// Asks for a time slice of `seconds` for the calling thread under the normal scheduler
/// (EEVDF, Linux 6.12 and later: sched_attr::sched_runtime of a SCHED_OTHER thread, 0.1–100 ms;
/// 0 restores the kernel's default; no privilege needed). A woken thread whose slice is shorter
/// than the running task's preempts it (the kernel's PREEMPT_SHORT) instead of waiting for that
/// task's slice to run out — up to the base slice, 0.7·(1 + log2 CPUs) ms: 1.4 ms on 2 cores.
/// True if the kernel took it (read back: an older kernel accepts the call, ignores the field).
bool request_sched_slice(double seconds);

/// --sched-slice must be 0 or lie in [1e-4, 0.1] s (the kernel's range): InputError otherwise.
void check_sched_slice(double seconds);

/// --rt-priority must lie in 0..99 (0: the normal scheduler): InputError otherwise.
void check_rt_priority(int priority);

/// --control-threads must lie in 0..64 (0: the default): InputError otherwise.
void check_control_threads(int n);

namespace detail {
/// What one control thread got when it set itself up.
struct ThreadGrant {
  bool realtime = false;
  bool sliced = false;
  int fifo_error = 0;  ///< errno of a refused SCHED_FIFO (0: granted or not asked)
};
/// Pins the calling thread to `core` (if ≥ 0), sets its timer slack to 1 ns, asks for the
/// slice and for SCHED_FIFO as the options say.
ThreadGrant set_up_control_thread(int core, const ControlThreadOptions& options);
/// One line for a refused SCHED_FIFO.
std::string fifo_refused_text(int priority, int error);
}  // namespace detail

/// Runs the process's loop on `threads` control threads (control_thread_count) until a turn
/// returns std::nullopt (a turn that sees stop_requested() returns it too).
///   turn()               under the lock: does what is due, returns what to wait for;
///   wait(w, first)       outside it: blocks for w; `first` is thread 0's, the one that may
///                        wait on DDS.
/// An exception in any thread ends them all and is rethrown here. `say` receives one line if
/// SCHED_FIFO was asked and refused.
template <class Wait, class Turn, class WaitFor, class Say>
ControlThreadsReport run_control_threads(std::size_t threads, const ControlThreadOptions& options, Turn&& turn,
                                         WaitFor&& wait, Say&& say) {
  if (threads == 0) threads = 1;
  const std::vector<int> cores = allowed_cores();
  std::mutex turn_lock;
  bool finished = false;
  std::exception_ptr failure;
  std::vector<detail::ThreadGrant> grants(threads);  // one per thread, written by that thread only
  auto control = [&](std::size_t index) {
    try {
      grants[index] = detail::set_up_control_thread(threads > 1 && !cores.empty() ? cores[index % cores.size()] : -1,
                                                    options);
      if (grants[index].fifo_error != 0 && index == 0) say(detail::fifo_refused_text(options.rt_priority, grants[index].fifo_error));
      for (;;) {
        std::optional<Wait> w;
        {
          const std::lock_guard<std::mutex> hold(turn_lock);
          if (finished) return;
          // A failed turn ends the others while the lock is still held: caught outside, the
          // lock would be free between the throw and the catch, and another thread could run
          // a turn after the failure.
          try {
            w = turn();
          } catch (...) {
            if (!failure) failure = std::current_exception();
            finished = true;
            return;
          }
          if (!w) {
            finished = true;
            return;
          }
        }
        wait(*w, index == 0);
      }
    } catch (...) {
      const std::lock_guard<std::mutex> hold(turn_lock);
      if (!failure) failure = std::current_exception();
      finished = true;
    }
  };
  if (threads <= 1) {
    control(0);
  } else {
    std::vector<std::thread> pool;
    for (std::size_t t = 0; t < threads; ++t) pool.emplace_back(control, t);
    for (std::thread& t : pool) t.join();
  }
  if (failure) std::rethrow_exception(failure);
  ControlThreadsReport r;
  r.threads = grants.size();
  r.realtime = !grants.empty();
  bool sliced = !grants.empty();
  for (const detail::ThreadGrant& g : grants) {
    r.realtime = r.realtime && g.realtime;
    sliced = sliced && g.sliced;
  }
  r.sched_slice_s = sliced ? options.sched_slice_s : 0.0;
  return r;
}

}  // namespace cotrack::runtime
