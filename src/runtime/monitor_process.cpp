#include "cotrack/runtime/monitor_process.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <thread>
#include <utility>
#include <vector>

#include "cotrack/runtime/clock.hpp"
#include "cotrack/runtime/cmd_vel.hpp"
#include "cotrack/runtime/conversions.hpp"
#include "cotrack/runtime/dds.hpp"
#include "cotrack/runtime/domain.hpp"
#include "cotrack/runtime/ros_bindings.hpp"
#include "cotrack/runtime/foreign_writers.hpp"
#include "cotrack/runtime/ros_graph.hpp"
#include "cotrack/runtime/stop.hpp"

namespace cotrack::runtime {
namespace {

using Wall = std::chrono::steady_clock;
constexpr const char* kMonitorNodeName = "cotrack_monitor";
/// Deep enough for every message between two looks, even when an unpaced lockstep fleet runs
/// far faster than the wall (best effort: a reader that overflows loses the oldest).
constexpr int kMonitorDepth = 4000;

}  // namespace

const char* end_name(MonitorOutcome::End e) noexcept {
  switch (e) {
    case MonitorOutcome::End::duration: return "duration reached";
    case MonitorOutcome::End::interrupted: return "interrupted";
    case MonitorOutcome::End::clock_stopped: return "the fleet went quiet";
    case MonitorOutcome::End::never_came: return "the fleet never came";
  }
  return "?";
}

MonitorOutcome run_monitor(const Scenario& s, const MonitorOptions& o, FleetMonitor& monitor,
                           const std::function<void(const MonitorEvent&)>& on_event,
                           const std::function<void(const std::string&)>& info) {
  install_stop_handlers();
  const RosBindings bindings = resolve_ros_bindings(s, {o.robot_prefix, o.cmd_vel, parse_ros_distro(o.ros_distro)});
  const Participant participant(o.domain, bindings.distro, o.security);
  const TopicNames topics = bindings.topics();
  const int n = s.num_robots();
  OriginListener origin_listener(participant);
  OdomOriginListener odom_origins(participant);
  FleetClock clock(participant, o.sim_time ? ClockSource::sim : ClockSource::system);
  std::vector<PoseReader> odom;  // [0]: the leader's odometry (world frame)
  std::vector<PoseInput> inputs;  // robots 1..N
  std::vector<std::string> odom_topics{TopicNames::leader_odom()};
  odom.emplace_back(participant, TopicNames::leader_odom(), PoseSource::world, kMonitorDepth);
  for (const RosBinding& b : bindings.robots) {
    odom.emplace_back(participant, b, kMonitorDepth);
    inputs.emplace_back(b, s.robots.at(static_cast<std::size_t>(b.robot - 1)).initial_pose);
    odom_topics.push_back(b.pose_dds());
  }
  // Broadcasts are published best effort, keep-last 1; a reader may keep more (history depth
  // plays no part in matching), so none is overwritten between two looks.
  std::vector<Reader<wire::Broadcast>> casts;
  for (const int j : monitor.senders())
    casts.emplace_back(participant, j == 0 ? TopicNames::leader_broadcast() : topics.broadcast(j),
                       QosProfile::subscribe_best_effort(kMonitorDepth));
  // Who writes on each robot's cmd_vel and on the broadcasts (runtime/foreign_writers.hpp).
  // The cmd_vel readers are never taken from: depth 1, only their matches count.
  std::vector<CmdVelReader> cmd_vel;
  ForeignWriterWatch foreign(participant);
  for (int i = 1; i <= n; ++i) {
    cmd_vel.emplace_back(participant, topics.cmd_vel(i), bindings.robot(i).cmd_vel_type);
    foreign.watch(cmd_vel.back().handle(), topics.cmd_vel(i), i, topics.ros_namespace(i) + "/" + kNodeName,
                  WatchedKind::cmd_vel);
  }
  for (std::size_t c = 0; c < casts.size(); ++c) {
    const int j = monitor.senders()[c];
    foreign.watch(casts[c].handle(), casts[c].topic(), j,
                  j == 0 ? std::string("/") + kLeaderNodeName : topics.ros_namespace(j) + "/" + kNodeName,
                  WatchedKind::broadcast);
  }
  WaitSet waitset(participant);
  for (const auto& r : odom) r.attach_data_to(waitset);
  // The commands, for the drives' wheel limits (rule saturation): only robots with a drive.
  std::vector<std::pair<int, CmdVelReader>> commands;
  for (int i = 1; i <= n; ++i)
    if (s.robots[static_cast<std::size_t>(i - 1)].drive) commands.emplace_back(i, CmdVelReader(participant, topics.cmd_vel(i), o.cmd_vel));
  for (const auto& [i, r] : commands) r.attach_to(waitset);
  for (const auto& r : casts) waitset.attach(r);
  clock.attach_to(waitset);
  RosGraph graph(participant);
  {
    const std::size_t node = graph.add_node("/", kMonitorNodeName);
    for (const auto& r : odom) graph.add_reader(node, r.handle());
    for (const auto& r : casts) graph.add_reader(node, r.handle());
    for (const auto& r : cmd_vel) graph.add_reader(node, r.handle());
    for (const auto& [i, r] : commands) graph.add_reader(node, r.handle());
    graph.add_reader(node, origin_listener.handle());
    graph.add_reader(node, odom_origins.handle());
    if (clock.handle()) graph.add_reader(node, clock.handle());
    graph.publish();
  }

  MonitorOutcome out;
  const auto deadline = Wall::now() + std::chrono::duration_cast<Wall::duration>(std::chrono::duration<double>(o.wait_s));
  const auto quiet_limit = std::chrono::duration<double>(o.clock_timeout_s);
  std::optional<TimeOrigin> origin;
  std::vector<bool> odom_heard(odom.size(), false);
  bool came = false;
  auto last_odom = Wall::now();
  const double horizon = o.duration_s.value_or(std::numeric_limits<double>::infinity());

  auto missing = [&] {
    std::vector<std::string> what;
    if (!origin) what.push_back(fmt::format("no time origin on {} (is the leader running?)", TopicNames::origin()));
    if (o.sim_time && !clock.now_ns()) what.push_back(fmt::format("no {} message", TopicNames::clock()));
    std::vector<std::string> unheard;
    for (std::size_t r = 0; r < odom.size(); ++r)
      if (!odom_heard[r]) unheard.push_back(odom_topics[r]);
    if (!unheard.empty()) what.push_back("no odometry on " + fmt::format("{}", fmt::join(unheard, ", ")));
    return fmt::format("{}", fmt::join(what, ", "));
  };
  // The fleet's clock at the previous look (sim time): a broadcast taken now was not there
  // then, so it arrived at that clock or later — its age on arrival is at least that − its
  // stamp (rule age). The clock at this look would bound it from above, but by the monitor's
  // own lag too: an unpaced lockstep fleet runs ahead of it (0.12 s measured on the paper's
  // example at T0 = 0.02 s).
  double previous_look_s = std::numeric_limits<double>::quiet_NaN();
  // Everything waiting, into the monitor; returns the fleet's clock now (seconds since the
  // origin; -inf before the first /clock).
  auto take = [&]() -> double {
    const std::optional<std::int64_t> now = clock.now_ns();
    const double now_s = now ? 1e-9 * static_cast<double>(*now - origin->ns) : -std::numeric_limits<double>::infinity();
    const double arrived_after_s = std::exchange(previous_look_s, std::isfinite(now_s) ? now_s : NAN);
    odom_origins.update(inputs);
    for (std::size_t r = 0; r < odom.size(); ++r)
      for (const HeardPose& m : odom[r].take()) {
        const double t_s = 1e-9 * static_cast<double>(m.stamp_ns - origin->ns);
        Pose world = m.pose;
        if (r > 0) {
          const PoseInput::Result in = inputs[r - 1].take(m.frame, m.pose, t_s);
          if (in.verdict != PoseInput::Verdict::used) continue;
          world = in.world;
        }
        monitor.on_odometry(static_cast<int>(r), t_s, world.x, world.y, world.theta, m.u.value_or(Velocity{}));
        odom_heard[r] = true;
        last_odom = Wall::now();
      }
    for (std::size_t c = 0; c < casts.size(); ++c)
      for (const auto& m : casts[c].take()) {
        const double stamp_s = 1e-9 * static_cast<double>(nanoseconds_of(m.message.header.stamp) - origin->ns);
        if (stamp_s > horizon + 1e-9) continue;  // after --duration: not part of what is monitored
        // When the monitor heard it, on the fleet's clock: sim time has no finer clock than
        // the newest /clock; the system clock's is DDS's take time.
        const double taken_s = o.sim_time ? now_s : 1e-9 * static_cast<double>(m.taken_at_ns - origin->ns);
        // Its age on arrival: on the system clock the take time − the stamp (the monitor's
        // wake-up adds to it); under sim time the lower bound above.
        monitor.on_broadcast(m.message.robot_id, m.message.k, stamp_s, taken_s,
                             o.sim_time ? arrived_after_s - stamp_s : taken_s - stamp_s);
      }
    for (auto& [i, r] : commands)
      for (const auto& c : r.take())  // a command counts from when the monitor took it
        if (std::isfinite(now_s) || !o.sim_time)
          monitor.on_command(i, o.sim_time ? now_s : 1e-9 * static_cast<double>(c.taken_at_ns - origin->ns), c.u);
    return now_s;
  };
  auto hand_out = [&](double until_s) {
    for (const MonitorEvent& e : monitor.advance(until_s)) on_event(e);
  };

  while (true) {
    if (stop_requested()) {
      out.end = MonitorOutcome::End::interrupted;
      break;
    }
    // Foreign writers are watched from the start, before the fleet's origin too (at t = 0 then).
    for (const ForeignWriter& f : foreign.poll()) {
      const std::optional<std::int64_t> now = clock.now_ns();
      const double t_s = origin && now ? 1e-9 * static_cast<double>(*now - origin->ns) : 0.0;
      monitor.on_foreign(t_s, f.robot, f.topic, foreign_writer_line(f));
    }
    if (!origin) {
      origin = origin_listener.wait(std::chrono::milliseconds(100));
      if (origin)
        info(fmt::format("cotrack monitor: t = 0 at {}.{:09d} s on the {} clock", origin->ns / 1'000'000'000,
                         origin->ns % 1'000'000'000, clock_source_name(origin->source)));
      if (origin && origin->source != clock.source())
        info(fmt::format("cotrack monitor: warning: the leader's origin is on the {} clock, the monitor follows the {} "
                         "clock ({}--sim-time)",
                         clock_source_name(origin->source), clock_source_name(clock.source()),
                         o.sim_time ? "drop " : "add "));
      else if (Wall::now() > deadline) {
        out.end = MonitorOutcome::End::never_came;
        out.missing = missing();
        break;
      }
      continue;
    }
    waitset.wait(std::chrono::milliseconds(50));
    const double now_s = take();
    out.last_clock_s = std::max(out.last_clock_s, now_s);
    if (!came) {
      came = std::all_of(odom_heard.begin(), odom_heard.end(), [](bool b) { return b; }) &&
             (!o.sim_time || clock.now_ns().has_value());
      if (came)
        info(fmt::format("cotrack monitor: hearing the fleet: the leader and {} robots, broadcasts of {} senders",
                         n, monitor.senders().size()));
      else if (Wall::now() > deadline) {
        out.end = MonitorOutcome::End::never_came;
        out.missing = missing();
        break;
      }
    }
    hand_out(std::min(now_s, horizon));
    if (now_s > horizon) {
      // The odometry of the last instants may still be on its way: a short, bounded last look.
      std::this_thread::sleep_for(std::chrono::milliseconds(150));
      take();
      hand_out(horizon);
      out.end = MonitorOutcome::End::duration;
      break;
    }
    if (came && Wall::now() - last_odom > quiet_limit) {
      out.end = MonitorOutcome::End::clock_stopped;
      break;
    }
  }
  for (const auto& r : odom) out.rejected += r.rejected();
  for (const PoseInput& in : inputs) out.wrong_frames += in.wrong_frames();
  for (const auto& r : casts) out.rejected += r.rejected();
  for (const auto& [i, r] : commands) out.rejected += r.rejected();
  return out;
}

}  // namespace cotrack::runtime
