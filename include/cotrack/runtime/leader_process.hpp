#pragma once
// The virtual leader on the network (`cotrack leader`).
//
// 0. If asked (subscriber_wait_s > 0), it waits at most that long (wall time) until the robots pinned to it have
//    subscribed to its broadcasts and `odom_readers` subscribers to its odometry, so that
//    nothing it sends from t = 0 on is lost to DDS discovery. Under sim time with
//    odom_readers > 0 it also waits, at t_0 after its odometry of t_0 (at most 0.4 s of wall
//    time), until every reliable reader of its odometry has acknowledged it: only then has
//    each reader matched the leader on its own side (a robot pinned to it checks its side
//    itself before its first sample). Its odometry is transient-local for that reason.
// 1. It fixes the fleet's time origin: on its clock (system or /clock), the current time plus
//    start_delay_s, rounded up to a whole second (so that an odometry rate that divides one
//    second stamps the sampling instants exactly under sim time), and announces it on
//    rt/cotrack/origin (clock.hpp), transient-local.
// 2. At each t_k = k·T0 after the origin it sends the leader's pose at t_k on
//    rt/leader/cotrack/broadcast (robot_id 0, sample index k, header stamp = the time it was
//    sent, and never before t_k) and publishes it on rt/leader/odom (stamp = origin + t_k, twist = (v0, ω0)(t_k)).
//    On the system clock each sample goes out T0/2 before t_k, stamped t_k: the leader's pose
//    at t_k is known before t_k, so the robots pinned to it hold it when their t_k comes
//    (NodeCore holds a sample it has not reached yet) and never wait for it, and its wake-ups
//    fall midway between the sampling instants, away from the nodes'.
//
// On the system clock its instants are kept by control threads (runtime/control_threads.hpp),
// as a node's are: two threads, one per core, sleep to each due instant; the first awake sends.
//
// The poses are the reference (re-01) integrated by the same leader stepper as the fleet
// engine (sim/leader_track.hpp: heading increments by collocation, positions by Gauss–Lobatto),
// from k = 0 on, whatever the wall clock does: a late instant is still sent, with its own
// pose, and counted as late.

#include <cstdint>
#include <optional>
#include <string>

#include "cotrack/runtime/clock.hpp"
#include "cotrack/runtime/control_threads.hpp"
#include "cotrack/runtime/dds.hpp"
#include "cotrack/sim/scenario.hpp"

namespace cotrack::runtime {

struct LeaderOptions {
  ClockSource clock = ClockSource::system;
  double start_delay_s = 1.0;         ///< origin ≥ now + this, on the fleet's clock
  std::optional<double> duration_s;   ///< the last instant sent is t ≥ duration (else: until stopped)
  double clock_wait_s = 30.0;         ///< sim time: give up (exit 1) if no /clock arrives in this long,
                                      ///< or if the clock then stands still this long (wall time)
  std::uint32_t odom_readers = 0;     ///< wait for this many subscribers of rt/leader/odom first
  double subscriber_wait_s = 0.0;     ///< the longest wait for the subscribers (wall time; 0: none)
  ControlThreadOptions control;       ///< the threads that send at each t_k, their slice, SCHED_FIFO
};

struct LeaderReport {
  TimeOrigin origin;
  std::uint64_t samples = 0;          ///< instants t_k broadcast
  std::uint64_t late = 0;             ///< sent more than one period after t_k
  double worst_lateness_s = 0.0;      ///< the largest (send time − t_k)
  double lateness_p50_s = 0.0;        ///< its median and p99 over the instants sent
  double lateness_p99_s = 0.0;
  ControlThreadsReport threads;       ///< the threads that sent them, and what they got
  bool clock_missing = false;         ///< sim time: no /clock arrived in clock_wait_s
  std::optional<std::int64_t> clock_stalled_ns;  ///< sim time: the clock stood here for clock_wait_s
  bool subscribers_missing = false;   ///< went on without every subscriber it waited for
  bool odometry_unacknowledged = false;  ///< sim time: a reader had not acknowledged the odometry of t_0 in time
  double odometry_ack_wait_s = 0.0;      ///< sim time: how long the leader waited at t_0 for those acknowledgements
};

/// InputError naming the option when the options cannot work with the scenario.
void validate(const LeaderOptions& options, const Scenario& scenario);

/// Announces the origin, then broadcasts until the duration passes or stop_requested().
/// `on_origin`, if given, is called once the origin is announced; `on_refused` with one line if
/// SCHED_FIFO was asked and refused.
LeaderReport run_leader(const Participant& participant, const Scenario& scenario, const LeaderOptions& options,
                        void (*on_origin)(const TimeOrigin&) = nullptr,
                        void (*on_refused)(const std::string&) = nullptr);

}  // namespace cotrack::runtime
