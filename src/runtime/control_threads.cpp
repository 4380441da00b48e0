#include "cotrack/runtime/control_threads.hpp"

#include <fmt/format.h>
#include <pthread.h>
#include <sched.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "cotrack/error.hpp"

namespace cotrack::runtime {
namespace {

/// The kernel's scheduling attributes of a thread (struct sched_attr of sched_setattr(2),
/// declared here: glibc has no wrapper for it).
struct SchedAttr {
  std::uint32_t size = sizeof(SchedAttr);
  std::uint32_t sched_policy = 0;
  std::uint64_t sched_flags = 0;
  std::int32_t sched_nice = 0;
  std::uint32_t sched_priority = 0;
  std::uint64_t sched_runtime = 0;
  std::uint64_t sched_deadline = 0;
  std::uint64_t sched_period = 0;
};

void pin_to_core(int core) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(core, &set);
  ::pthread_setaffinity_np(::pthread_self(), sizeof set, &set);  // best effort: unpinned, it still works
}

}  // namespace

std::size_t control_thread_count(ClockSource clock, const ControlThreadOptions& o, std::size_t cores) {
  if (clock != ClockSource::system || cores < 2) return 1;  // sim time: the clock moves by messages
  const std::size_t wanted = o.threads > 0 ? static_cast<std::size_t>(o.threads) : 2;
  return std::min(wanted, cores);
}

std::vector<int> allowed_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  std::vector<int> out;
  if (::sched_getaffinity(0, sizeof set, &set) != 0) return out;
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &set)) out.push_back(c);
  return out;
}

bool request_sched_slice(double seconds) {
  const auto slice_ns = static_cast<std::uint64_t>(std::llround(seconds * 1e9));
  SchedAttr attr;
  attr.sched_policy = SCHED_OTHER;
  attr.sched_nice = ::getpriority(PRIO_PROCESS, 0);  // this thread's (Linux), kept as it is
  attr.sched_runtime = slice_ns;
  if (::syscall(SYS_sched_setattr, 0, &attr, 0U) != 0) return false;
  if (slice_ns == 0) return true;  // the default restored
  SchedAttr back;
  if (::syscall(SYS_sched_getattr, 0, &back, sizeof back, 0U) != 0) return false;
  return back.sched_runtime == slice_ns;
}

void check_sched_slice(double s) {
  if (!(s == 0 || (s >= 1e-4 && s <= 0.1)))
    throw InputError({"--sched-slice", 0, ""}, "expected a time slice in [0.0001, 0.1] s (the kernel's range), or 0 for its default");
}

void check_rt_priority(int p) {
  if (p < 0 || p > 99)
    throw InputError({"--rt-priority", 0, ""}, "expected a SCHED_FIFO priority in 1..99 (0: the normal scheduler)");
}

void check_control_threads(int n) {
  if (n < 0 || n > 64)
    throw InputError({"--control-threads", 0, ""}, "expected a number of control threads in 1..64 (0: the default)");
}

namespace detail {

ThreadGrant set_up_control_thread(int core, const ControlThreadOptions& o) {
  ThreadGrant g;
  if (core >= 0) pin_to_core(core);
  // Its timers expire when due: the kernel's default slack for a normal thread (50 µs) would
  // be added to the wake-up at every t_k. (A real-time thread has none.)
  ::prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  if (o.sched_slice_s > 0) g.sliced = request_sched_slice(o.sched_slice_s);
  if (o.rt_priority > 0) {
    // This thread only (Linux: a tid): the wake-up at t_k then preempts every normal task —
    // another build, Cyclone's receive threads, the plant. Refused without the privilege.
    sched_param sp{};
    sp.sched_priority = o.rt_priority;
    const int rc = ::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &sp);
    g.realtime = rc == 0;
    g.fifo_error = rc;
  }
  return g;
}

std::string fifo_refused_text(int priority, int error) {
  return fmt::format("SCHED_FIFO priority {} refused ({}); running under the normal scheduler", priority,
                     std::strerror(error));
}

}  // namespace detail
}  // namespace cotrack::runtime
