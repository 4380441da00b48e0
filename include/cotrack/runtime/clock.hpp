#pragma once
// The fleet's clock and its common origin t = 0.
//
// Every process of a fleet reads time from one source:
//   - ClockSource::system — the system clock (CLOCK_REALTIME; clocks of several machines are
//     assumed synchronised, e.g. by NTP/PTP);
//   - ClockSource::sim — the newest rosgraph_msgs/Clock heard on rt/clock, as ROS 2 nodes with
//     use_sim_time do (cotrack plant --sim-time publishes it, so does a Gazebo setup).
// Times are integer nanoseconds on that source: since the epoch, or since the simulator's 0.
//
// The leader announces the origin, the clock time at which t = 0, on rt/cotrack/origin as a
// cotrack_msgs/Origin (msg/Origin.msg): stamp = the origin, clock = SYSTEM or SIM (the source
// it is on). Not a std_msgs/Header: ROS tools read a Header's frame_id as a TF frame.
// It is reliable and transient-local with depth 1, so a process that starts (or restarts)
// later still receives it; the announcer keeps its writer for as long as it lives.

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "cotrack/runtime/dds.hpp"
#include "cotrack/runtime/wire.hpp"

namespace cotrack::runtime {

enum class ClockSource { system, sim };
const char* clock_source_name(ClockSource s) noexcept;  ///< "system" | "sim"

struct TimeOrigin {
  std::int64_t ns = 0;  ///< the clock's time at t = 0
  ClockSource source = ClockSource::system;
};

/// Publishes the origin, transient-local; keep it alive for as long as the fleet runs.
class OriginAnnouncer {
 public:
  OriginAnnouncer(const Participant& participant, const TimeOrigin& origin);
  const TimeOrigin& origin() const noexcept { return origin_; }
  /// The writer's DDS handle (for runtime/ros_graph.hpp).
  dds_entity_t handle() const noexcept { return writer_.handle(); }

 private:
  TimeOrigin origin_;
  Writer<wire::Origin> writer_;
};

/// Receives the origin (also when it was announced before this process started).
class OriginListener {
 public:
  explicit OriginListener(const Participant& participant);
  /// The newest origin heard so far, without blocking. Announcements whose clock is neither
  /// SYSTEM nor SIM (or that are malformed) are dropped and counted (ignored()).
  std::optional<TimeOrigin> poll();
  /// Waits at most `timeout` (returns early on stop_requested()).
  std::optional<TimeOrigin> wait(std::chrono::nanoseconds timeout);
  std::uint64_t ignored() const noexcept { return reader_.rejected(); }
  /// The reader's DDS handle (for runtime/ros_graph.hpp).
  dds_entity_t handle() const noexcept { return reader_.handle(); }

 private:
  Reader<wire::Origin> reader_;
  std::optional<TimeOrigin> origin_;
};

/// Now on the fleet's clock, and bounded waits for it to reach a time.
class FleetClock {
 public:
  /// For ClockSource::sim, subscribes to rt/clock (best effort, depth 1).
  FleetClock(const Participant& participant, ClockSource source);
  ClockSource source() const noexcept { return source_; }

  /// The system clock, or the newest /clock heard (nullopt until the first one arrives).
  std::optional<std::int64_t> now_ns();
  /// Sleeps until the clock reaches `target_ns`, at most `max_wait` of wall time, returning
  /// early on stop_requested(). Returns the clock's time when it stopped waiting (nullopt:
  /// sim time and no /clock yet). Reached if the result is ≥ target_ns.
  std::optional<std::int64_t> wait_until(std::int64_t target_ns, std::chrono::nanoseconds max_wait);
  /// Sim time: wakes `waitset` when a /clock message arrives (system time: nothing to attach).
  void attach_to(WaitSet& waitset) const {
    if (clock_) waitset.attach(*clock_);
  }
  /// /clock messages heard, and dropped as invalid (sim only).
  std::uint64_t clock_messages() const noexcept;
  /// The /clock reader's DDS handle; 0 on the system clock (for runtime/ros_graph.hpp).
  dds_entity_t handle() const noexcept { return clock_ ? clock_->handle() : 0; }
  std::uint64_t clock_rejected() const noexcept;

 private:
  void drain();
  ClockSource source_;
  std::unique_ptr<Reader<wire::Clock>> clock_;
  std::optional<std::int64_t> latest_;
};

}  // namespace cotrack::runtime
