// How many control threads a node host runs (runtime/node_process.hpp): one per core at most,
// two by default on the system clock, one under sim time, where the clock moves by messages.
#include <gtest/gtest.h>
#include <sys/syscall.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>

#include "cotrack/error.hpp"
#include "cotrack/runtime/node_process.hpp"

namespace cotrack::runtime {
namespace {

NodeProcessOptions options(ClockSource clock, int threads) {
  NodeProcessOptions o;
  o.clock = clock;
  o.control_threads = threads;
  return o;
}

TEST(ControlThreads, TwoByDefaultOnTheSystemClockWithTwoCoresOrMore) {
  EXPECT_EQ(control_thread_count(options(ClockSource::system, 0), 2), 2u);
  EXPECT_EQ(control_thread_count(options(ClockSource::system, 0), 8), 2u);
  EXPECT_EQ(control_thread_count(options(ClockSource::system, 0), 1), 1u);
}

TEST(ControlThreads, AsManyAsAskedButNeverMoreThanOnePerCore) {
  EXPECT_EQ(control_thread_count(options(ClockSource::system, 1), 4), 1u);
  EXPECT_EQ(control_thread_count(options(ClockSource::system, 3), 4), 3u);
  EXPECT_EQ(control_thread_count(options(ClockSource::system, 3), 2), 2u);
  EXPECT_EQ(control_thread_count(options(ClockSource::system, 64), 1), 1u);
}

TEST(ControlThreads, OneUnderSimTime) {
  EXPECT_EQ(control_thread_count(options(ClockSource::sim, 0), 4), 1u);
  EXPECT_EQ(control_thread_count(options(ClockSource::sim, 4), 4), 1u);
}

TEST(ControlThreads, ACountOutsideZeroToSixtyFourIsBadInput) {
  EXPECT_NO_THROW(check_control_threads(0));
  EXPECT_NO_THROW(check_control_threads(64));
  EXPECT_THROW(check_control_threads(-1), InputError);
  EXPECT_THROW(check_control_threads(65), InputError);
}

/// The running kernel is at least major.minor (uname).
bool kernel_at_least(int major, int minor) {
  utsname u{};
  if (::uname(&u) != 0) return false;
  int a = 0, b = 0;
  if (std::sscanf(u.release, "%d.%d", &a, &b) != 2) return false;
  return a > major || (a == major && b >= minor);
}

/// The calling thread's EEVDF slice in ns, as /proc shows it (-1 if it shows none).
long proc_slice_ns() {
  std::ifstream in("/proc/thread-self/sched");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("se.slice", 0) == 0) return std::stol(line.substr(line.find(':') + 1));
  return -1;
}

// Linux 6.12 gave SCHED_OTHER threads a slice of their own (sched_attr::sched_runtime); an
// older kernel accepts the call and ignores it, and the read-back says so. On a thread of its
// own, so that the test's thread keeps its attributes.
TEST(SchedSlice, TheKernelGrantsTheShortestSliceFromLinux612On) {
  // A sandbox may refuse the calls themselves (seccomp): then there is nothing to check.
  struct {
    std::uint32_t size = 48;
    std::uint32_t rest[11] = {};
  } attr;
  if (::syscall(SYS_sched_getattr, 0, &attr, sizeof attr, 0U) != 0) GTEST_SKIP() << "sched_getattr refused here";
  bool granted = false, restored = false;
  long shown = -1, shown_after = -1;
  std::thread t([&] {
    granted = request_sched_slice(1e-4);
    shown = proc_slice_ns();
    restored = request_sched_slice(0.0);
    shown_after = proc_slice_ns();
  });
  t.join();
  EXPECT_EQ(granted, kernel_at_least(6, 12));
  EXPECT_TRUE(restored);
  if (granted && shown >= 0) {
    EXPECT_EQ(shown, 100000);       // what the scheduler itself reports for the thread
    EXPECT_GT(shown_after, 100000);  // back to the base slice, 0.75·(1 + log2 CPUs) ms
  }
}

}  // namespace
}  // namespace cotrack::runtime
