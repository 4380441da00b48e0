#pragma once
// What a request would cost, said before it is started, and the documented limits above
// which the command line refuses it (exit 2, naming the key or option to change) unless
// --force. docs/reliability.md says why each limit is where it is.

#include <cstdint>
#include <string>

#include "cotrack/sim/scenario.hpp"

namespace cotrack::cli {

struct Limits {
  /// Estimated bytes of CSV a command writes (4 GiB): 40 times the paper's example at
  /// 10^4 s; above it a typo (an output period of 1e-9 s) would fill a disk.
  static constexpr double max_output_bytes = 4.0 * 1024 * 1024 * 1024;
  /// Robot-samples of `cotrack run` (10^8, about 3 minutes at the general simulator's
  /// 1-2 µs per robot and sample); `cotrack fleet` is the engine for more.
  static constexpr double max_run_robot_samples = 1e8;
  /// Robot-intervals of `cotrack fleet` (10^11, about 20 minutes at 10 ns each on one core).
  static constexpr double max_fleet_robot_intervals = 1e11;
  /// Runs of one `cotrack sweep` process (10^6): each run is a whole simulation, and the
  /// writer keeps one slot per run in memory.
  static constexpr double max_sweep_runs = 1e6;
  /// Radians the leader turns over [0, t_final] (10^6, the paper's leader turns 80 rad in
  /// 100 s): its path is integrated at a few steps per radian.
  static constexpr double max_leader_turn_rad = 1e6;
  /// Periods of `cotrack analyze --sweep-period A:B:N` (1000): each is a simulation of the
  /// whole horizon (about 0.1 s for the paper's example, longer for slow periods).
  static constexpr int max_period_sweep_points = 1000;
  /// Robots for which `validate` and `analyze` decompose the dense N×N matrices of the graph
  /// (eigenvalues, SVDs: O(N³); 1000 robots take about 3 s, 7000 about 20 minutes).
  static constexpr int max_dense_robots = 1000;
  /// Bytes of memory a command may plan to allocate: half the machine's physical memory.
  static double max_memory_bytes();
};

/// "12.3 MB", "4.4 PB": a byte count for people.
std::string human_bytes(double bytes);
/// "2.5e+16" or "12500": a count for people.
std::string human_count(double n);

/// Refuses (InputError at `source`, `key`) unless `force` when `amount > limit`; the
/// message says `what` the request would cost, the limit, `change` (what to change) and
/// that --force overrides.
void refuse_above(double amount, double limit, const std::string& what, const std::string& source,
                  const std::string& key, const std::string& change, bool force);
/// The same, the limit shown in bytes.
void refuse_bytes_above(double amount, double limit, const std::string& what, const std::string& source,
                        const std::string& key, const std::string& change, bool force);

/// The largest |ω0(t)| × t_final, sampled at 1001 times of [0, t_final]: about how far the
/// leader turns. Refused above Limits::max_leader_turn_rad, naming leader.omega.
double check_leader_turn(const Scenario& s, bool force);

/// Installs a SIGINT handler for its lifetime; interrupted() is then true after Ctrl-C,
/// and throw_if_interrupted() throws Interrupted, whose unwinding removes staged output.
class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
  static bool interrupted();
  static void throw_if_interrupted();
};

/// Thrown by InterruptScope::throw_if_interrupted(); main() exits 130 (128 + SIGINT).
struct Interrupted {};

}  // namespace cotrack::cli
