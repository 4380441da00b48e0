#include "cotrack/runtime/node_process.hpp"

#include <fmt/format.h>
#include <pthread.h>
#include <sched.h>
#include <sys/prctl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <optional>
#include <thread>
#include <vector>

#include "cotrack/runtime/conversions.hpp"
#include "cotrack/runtime/domain.hpp"
#include "cotrack/runtime/stop.hpp"
#include "cotrack/sim/leader_path.hpp"

namespace cotrack::runtime {

double quantile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = p * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

NodeProcessReport run_node(const Participant& participant, const Scenario& s, const NodeProcessOptions& o,
                           void (*log)(const std::string&)) {
  NodeProcessReport report;
  NodeCore core(s, o.robot, o.core);  // checks the robot id and the law first
  const TopicNames topics(o.robot_prefix);
  const int i = o.robot;

  OriginListener origin_listener(participant);
  FleetClock clock(participant, o.clock);
  Reader<wire::Odometry> odom(participant, topics.odom(i), QosProfile::subscribe_best_effort());
  std::vector<Reader<wire::Broadcast>> heard;
  for (const InNeighbour& nb : s.graph.in_neighbours(i))
    heard.emplace_back(participant, nb.j == 0 ? TopicNames::leader_broadcast() : topics.broadcast(nb.j),
                       QosProfile::broadcast());
  Writer<wire::Broadcast> own(participant, topics.broadcast(i), QosProfile::broadcast());
  CmdVelWriter cmd(participant, topics.cmd_vel(i), o.cmd_vel, topics.robot_name(i) + "/base_link");
  std::optional<Writer<wire::Ready>> ready;
  if (o.clock == ClockSource::sim) ready.emplace(participant, topics.ready(i), QosProfile::ready());
  // The node wakes for its in-neighbours' broadcasts, the clock and what it has due — not for
  // each odometry message (100 Hz): it uses one per sample and takes them when it wakes. On a
  // 2-core machine with 20 nodes those wake-ups were most of the CPU at each t_k.
  WaitSet waitset(participant);
  for (const auto& r : heard) waitset.attach(r);
  clock.attach_to(waitset);

  auto say = [&](const std::string& line) {
    if (log) log(line);
  };
  // Its timers expire when due: the kernel's default slack for a normal thread (50 µs) would
  // be added to the wake-up at every t_k. (A real-time thread has none.)
  ::prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  if (o.rt_priority > 0) {
    // This thread only (Linux: a tid): the wake-up at t_k then preempts every normal task —
    // another build, Cyclone's receive threads, the plant. Refused without the privilege.
    sched_param sp{};
    sp.sched_priority = o.rt_priority;
    const int rc = ::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &sp);
    report.realtime = rc == 0;
    if (rc != 0)
      say(fmt::format("robot {}: SCHED_FIFO priority {} refused ({}); running under the normal scheduler", i,
                      o.rt_priority, std::strerror(rc)));
  }

  std::optional<TimeOrigin> origin;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::nanoseconds(nanoseconds_from_seconds(o.origin_wait_s));
  while (!origin && !stop_requested()) {
    origin = origin_listener.wait(std::chrono::milliseconds(100));
    if (!origin && std::chrono::steady_clock::now() > give_up) {
      report.origin_missing = true;
      return report;
    }
  }
  if (!origin) return report;
  say(fmt::format("robot {}: t = 0 at {} ns; {} in-neighbour(s)", i, origin->ns, heard.size()));
  // Connected before the first sample (at most connect_wait_s): a writer and a reader that DDS
  // discovery has not matched yet lose what is sent, and the first gathers would wait in vain.
  {
    std::uint32_t out_degree = 0;
    for (int j = 1; j <= s.num_robots(); ++j)
      for (const InNeighbour& nb : s.graph.in_neighbours(j)) out_degree += nb.j == i ? 1 : 0;
    auto connected = [&] {
      if (odom.matched_writers() < 1 || own.matched_readers() < out_degree) return false;
      for (const auto& r : heard)
        if (r.matched_writers() < 1) return false;
      return true;
    };
    const auto limit = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.connect_wait_s);
    while (!connected() && !stop_requested() && std::chrono::steady_clock::now() < limit)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (!connected()) say(fmt::format("robot {}: not every neighbour or its base is on the network after {} s; going on",
                                      i, o.connect_wait_s));
  }
  auto seconds = [&](std::int64_t ns) { return 1e-9 * static_cast<double>(ns - origin->ns); };

  // The heading is unwrapped from the first odometry on; its branch is the scenario's choice:
  // as is, or nearest the leader's heading θ0(t) at that first odometry — θ0(0) for a node that
  // starts with the fleet, the fleet's current turn for one restarted later (the leader has
  // turned ∫ω0 since, possibly many times 2π, and its robots with it).
  std::optional<HeadingUnwrapper> unwrap;
  auto unwrapper_for = [&](double t_first_s) {
    if (s.runtime.initial_branch != InitialBranch::nearest_leader) return HeadingUnwrapper();
    const Pose& start = s.leader.initial_pose();
    if (t_first_s <= 0) return HeadingUnwrapper(start.theta);
    return HeadingUnwrapper(advance_along_leader(s.leader, start, 0.0, t_first_s).theta);
  };
  double offset_sum = 0.0;
  // Sim time: the answer to the clock (Ready), what was last sent and when a gather began.
  using WallClock = std::chrono::steady_clock;
  const auto hold_limit = std::chrono::nanoseconds(nanoseconds_from_seconds(o.lockstep_hold_s));
  std::optional<WallClock::time_point> holding_since;
  WallClock::time_point ready_sent_at{};
  wire::Ready last_ready;
  bool hold_expired_counted = false;
  auto answer_clock = [&](std::int64_t now_ns, double now_s) {
    const auto wall = WallClock::now();
    // The clock stands at t_k until the sample's messages are in (and, for a node that just
    // started, until its first odometry is), for at most hold_limit of wall time.
    if ((core.gathering() && core.awaiting_from_network() > 0) || core.awaiting_odometry(now_s)) {
      if (!holding_since) holding_since = wall, hold_expired_counted = false;
      if (wall - *holding_since < hold_limit) return;
      if (!hold_expired_counted) ++report.holds_expired, hold_expired_counted = true;
    } else {
      holding_since.reset();
    }
    wire::Ready r;
    r.header = {time_from_nanoseconds(now_ns), topics.robot_name(i)};
    r.robot_id = i;
    const std::int64_t until = std::max(origin->ns + nanoseconds_from_seconds(core.next_wakeup_s()), now_ns + 1);
    r.until = time_from_nanoseconds(until);
    r.commands = core.stats().commands;
    const bool changed = nanoseconds_of(r.until) != nanoseconds_of(last_ready.until) || r.commands != last_ready.commands;
    // Repeated now and then, for a simulator that (re)started after the last one.
    if (!changed && wall - ready_sent_at < std::chrono::milliseconds(200)) return;
    ready->write(r);
    ++report.ready_sent;
    last_ready = r;
    ready_sent_at = wall;
  };
  while (!stop_requested()) {
    const std::optional<std::int64_t> now_ns = clock.now_ns();
    if (!now_ns) {  // sim time before the first /clock: nothing is commanded
      clock.wait_until(INT64_MIN + 1, std::chrono::milliseconds(100));
      continue;
    }
    const double t = seconds(*now_ns);
    if (o.duration_s && t > *o.duration_s) break;
    for (const Received<wire::Odometry>& m : odom.take()) {
      const std::optional<PlanarOdometry> p = planar_of(m.message);
      if (!p) continue;
      if (!unwrap) unwrap = unwrapper_for(seconds(p->stamp_ns));
      core.on_odometry(seconds(p->stamp_ns), {p->x, p->y, unwrap->feed(p->yaw)}, t);
    }
    for (auto& r : heard)
      for (const Received<wire::Broadcast>& m : r.take()) {
        const double sent = seconds(nanoseconds_of(m.message.header.stamp));
        offset_sum += t - sent;
        ++report.offset_samples;
        core.on_broadcast(message_of(m.message.robot_id, m.message.k, sent, pose_of(m.message)), t);
      }
    const NodeStep step = core.poll(t);
    if (step.broadcast) {
      own.write(broadcast_msg(i, step.broadcast->k, step.broadcast->pose, time_from_nanoseconds(*now_ns)));
    }
    if (step.command) cmd.write(*step.command, time_from_nanoseconds(*now_ns));
    if (ready) answer_clock(*now_ns, t);
    for (const NodeEvent& e : core.take_events()) {
      report.events.push_back(e);
      switch (e.kind) {
        case NodeEvent::Kind::stale:
          say(fmt::format("robot {}: t = {:.3f} s: in-neighbour {} silent for more than {} s: left out of the sums",
                          i, e.t_s, e.neighbour, s.runtime.stale_after(s.controller.period_s)));
          break;
        case NodeEvent::Kind::recovered:
          say(fmt::format("robot {}: t = {:.3f} s: in-neighbour {} speaks again", i, e.t_s, e.neighbour));
          break;
        case NodeEvent::Kind::lost_path:
          say(fmt::format("robot {}: t = {:.3f} s: every in-neighbour is silent: lost its path to the leader", i, e.t_s));
          break;
        case NodeEvent::Kind::regained_path:
          say(fmt::format("robot {}: t = {:.3f} s: hears an in-neighbour again", i, e.t_s));
          break;
        case NodeEvent::Kind::odom_timeout:
          say(fmt::format("robot {}: t = {:.3f} s: no odometry for {} s: commanding zero velocity (safe stop)", i, e.t_s,
                          s.runtime.odom_timeout(s.controller.period_s)));
          break;
        case NodeEvent::Kind::odom_back:
          say(fmt::format("robot {}: t = {:.3f} s: odometry is back", i, e.t_s));
          break;
        case NodeEvent::Kind::skipped_samples:
          say(fmt::format("robot {}: t = {:.3f} s: fell behind, skipped {} sample(s)", i, e.t_s, e.count));
          break;
      }
    }
    // Sleep until the next thing due, or (in a gather, and under sim time) a message.
    //
    // System clock, outside a gather: nothing a message could change is due before
    // next_wakeup — a broadcast that comes in meanwhile is of a sample already latched or of
    // one whose t_k is not yet reached, and is taken at the wake-up. So the node sleeps to the
    // absolute instant on the clock t_k is defined on (CLOCK_REALTIME, TIMER_ABSTIME): a
    // relative time-out computed from the clock read at the top of this iteration woke it
    // late by whatever the iteration had cost since (0.8 ms at p99 with 20 nodes on 2 cores),
    // and every broadcast of a late neighbour woke it for nothing. In a gather it waits on the
    // wait set, to the gather's end counted from a fresh reading of the clock.
    const std::int64_t due_ns = origin->ns + nanoseconds_from_seconds(core.next_wakeup_s());
    if (o.clock == ClockSource::system) {
      if (core.awaiting_odometry(seconds(system_now_ns()))) {
        odom.wait(std::chrono::milliseconds(1));  // a node that has had no odometry yet: until it comes
      } else if (!core.gathering()) {
        clock.wait_until(due_ns, std::chrono::milliseconds(100));
      } else if (const std::int64_t left_ns = due_ns - system_now_ns(); left_ns > 0) {
        waitset.wait(std::chrono::nanoseconds(std::min<std::int64_t>(left_ns, 100'000'000)));
      }
    } else {
      // Under sim time the clock moves with /clock messages, which wake the wait set; a held
      // gather wakes within 1 ms to check its wall limit.
      waitset.wait(std::chrono::milliseconds(holding_since ? 1 : 50));
    }
  }
  report.stats = core.stats();
  report.clock_offset_s = report.offset_samples ? offset_sum / static_cast<double>(report.offset_samples) : 0.0;
  return report;
}

}  // namespace cotrack::runtime
