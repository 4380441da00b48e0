// The control threads of a node host or the leader (runtime/control_threads.hpp): how many (one
// per core at most, two by default on the system clock, one under sim time, where the clock
// moves by messages), that their turns are one at a time, in order, each done once, and the
// slice the kernel grants them.
#include <gtest/gtest.h>
#include <sys/syscall.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <atomic>
#include <chrono>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "cotrack/error.hpp"
#include "cotrack/runtime/control_threads.hpp"

namespace cotrack::runtime {
namespace {

std::size_t count(ClockSource clock, int threads, std::size_t cores) {
  ControlThreadOptions o;
  o.threads = threads;
  return control_thread_count(clock, o, cores);
}

TEST(ControlThreads, TwoByDefaultOnTheSystemClockWithTwoCoresOrMore) {
  EXPECT_EQ(count(ClockSource::system, 0, 2), 2u);
  EXPECT_EQ(count(ClockSource::system, 0, 8), 2u);
  EXPECT_EQ(count(ClockSource::system, 0, 1), 1u);
}

TEST(ControlThreads, AsManyAsAskedButNeverMoreThanOnePerCore) {
  EXPECT_EQ(count(ClockSource::system, 1, 4), 1u);
  EXPECT_EQ(count(ClockSource::system, 3, 4), 3u);
  EXPECT_EQ(count(ClockSource::system, 3, 2), 2u);
  EXPECT_EQ(count(ClockSource::system, 64, 1), 1u);
}

TEST(ControlThreads, OneUnderSimTime) {
  EXPECT_EQ(count(ClockSource::sim, 0, 4), 1u);
  EXPECT_EQ(count(ClockSource::sim, 4, 4), 1u);
}

TEST(ControlThreads, ACountOutsideZeroToSixtyFourIsBadInput) {
  EXPECT_NO_THROW(check_control_threads(0));
  EXPECT_NO_THROW(check_control_threads(64));
  EXPECT_THROW(check_control_threads(-1), InputError);
  EXPECT_THROW(check_control_threads(65), InputError);
}

// Two threads sleep to the same due instants (every 2 ms on the system clock); each instant
// is taken by exactly one turn, the turns never overlap, the instants are taken in order, and
// a turn that returns nothing ends both threads.
TEST(ControlThreads, EachDueInstantIsTakenOnceByOneTurnAtATimeInOrder) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  constexpr int kInstants = 50;
  int next = 0;  // the next instant due; written under the threads' lock only
  std::vector<int> taken;
  std::atomic<int> inside{0}, overlaps{0}, empty_turns{0};
  ControlThreadOptions o;
  o.threads = 2;
  o.sched_slice_s = 0;
  const ControlThreadsReport r = run_control_threads<Clock::time_point>(
      2, o,
      [&]() -> std::optional<Clock::time_point> {
        if (inside.fetch_add(1) != 0) ++overlaps;
        std::optional<Clock::time_point> w;
        const auto due = start + std::chrono::milliseconds(2 * next);
        if (Clock::now() >= due) {
          taken.push_back(next);
          ++next;
        } else {
          ++empty_turns;
        }
        if (next < kInstants) w = start + std::chrono::milliseconds(2 * next);
        inside.fetch_sub(1);
        return w;
      },
      [](const Clock::time_point& until, bool) { std::this_thread::sleep_until(until); },
      [](const std::string&) {});
  EXPECT_EQ(r.threads, 2u);
  EXPECT_EQ(overlaps.load(), 0);
  ASSERT_EQ(taken.size(), static_cast<std::size_t>(kInstants));
  for (int k = 0; k < kInstants; ++k) EXPECT_EQ(taken[static_cast<std::size_t>(k)], k);
  // Both threads woke at (nearly) every instant: the one that came second found it taken.
  EXPECT_GT(empty_turns.load(), 0);
}

TEST(ControlThreads, AnExceptionInATurnEndsEveryThreadAndIsRethrown) {
  ControlThreadOptions o;
  o.sched_slice_s = 0;
  int turns = 0;
  EXPECT_THROW(run_control_threads<int>(
                   2, o,
                   [&]() -> std::optional<int> {
                     if (++turns == 3) throw std::runtime_error("a turn failed");
                     return 0;
                   },
                   [](int, bool) { std::this_thread::sleep_for(std::chrono::microseconds(100)); },
                   [](const std::string&) {}),
               std::runtime_error);
  EXPECT_EQ(turns, 3);  // no turn after the failure
}

TEST(ControlThreads, ARefusedFifoPriorityIsSaidOnceAndTheThreadsRunOn) {
  // Under the privilege (root, CAP_SYS_NICE) it is granted instead: then nothing is said.
  ControlThreadOptions o;
  o.rt_priority = 1;
  o.sched_slice_s = 0;
  std::vector<std::string> said;
  int turns = 0;
  const ControlThreadsReport r = run_control_threads<int>(
      2, o, [&]() -> std::optional<int> { return ++turns < 4 ? std::optional<int>(0) : std::nullopt; },
      [](int, bool) {}, [&](const std::string& line) { said.push_back(line); });
  EXPECT_EQ(turns, 4);
  if (r.realtime) {
    EXPECT_TRUE(said.empty());
  } else {
    ASSERT_EQ(said.size(), 1u);
    EXPECT_NE(said[0].find("SCHED_FIFO priority 1 refused"), std::string::npos) << said[0];
  }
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
