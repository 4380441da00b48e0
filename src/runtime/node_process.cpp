#include "cotrack/runtime/node_process.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include "cotrack/error.hpp"
#include "cotrack/runtime/conversions.hpp"
#include "cotrack/runtime/domain.hpp"
#include "cotrack/runtime/foreign_writers.hpp"
#include "cotrack/runtime/ros_graph.hpp"
#include "cotrack/runtime/stop.hpp"
#include "cotrack/runtime/tf.hpp"
#include "cotrack/sim/leader_path.hpp"

namespace cotrack::runtime {

namespace {

/// The core's options in this process. On the system clock sample 0's broadcast goes out T0/2
/// before t_0 (NodeOptions::start_lead_s): ample for a first delivery on a fresh link, which
/// took up to 4 ms under ASan where a later one takes 1 ms, and well inside the second the
/// leader leaves before t_0. Under sim time the clock jumps to t_0 and a lockstep latch has no
/// lag to save.
/// On the system clock a gather whose deadline the node sees this late is given the lateness
/// back (NodeOptions::late_wake_s): twice the largest sampling jitter p99 measured on a quiet
/// machine (0.5 ms, docs/runtime.md), so a normal wake-up never extends one.
constexpr double kLateWakeS = 1e-3;

NodeOptions core_options(const NodeProcessOptions& o, const Scenario& s) {
  NodeOptions c = o.core;
  if (o.clock == ClockSource::system && c.start_lead_s == 0) c.start_lead_s = s.controller.period_s / 2;
  if (o.clock == ClockSource::system && c.late_wake_s == 0) c.late_wake_s = kLateWakeS;
  return c;
}

/// One hosted robot's controller and its topics, and what its loop keeps between wake-ups.
struct HostedRobot {
  HostedRobot(const Participant& participant, const Scenario& s, int robot, const NodeProcessOptions& o,
              const TopicNames& topics, const RosBinding& binding)
      : i(robot),
        core(s, robot, core_options(o, s)),  // checks the robot id and the law first
        odom(participant, binding),
        input(binding, s.robots[static_cast<std::size_t>(robot - 1)].initial_pose),
        own(participant, topics.broadcast(robot), QosProfile::broadcast()),
        cmd(participant, binding.cmd_vel_dds(), binding.cmd_vel_type, binding.base_frame),
        name(topics.robot_name(robot)) {
    for (const InNeighbour& nb : s.graph.in_neighbours(robot))
      heard.emplace_back(participant, nb.j == 0 ? TopicNames::leader_broadcast() : topics.broadcast(nb.j),
                         QosProfile::broadcast());
    if (o.clock == ClockSource::sim) ready.emplace(participant, topics.ready(robot), QosProfile::ready());
    for (int j = 1; j <= s.num_robots(); ++j)
      for (const InNeighbour& nb : s.graph.in_neighbours(j)) out_degree += nb.j == robot ? 1 : 0;
    report.robot = robot;
  }

  bool connected() const {
    if (odom.matched_writers() < 1 || own.matched_readers() < out_degree) return false;
    for (const auto& r : heard)
      if (r.matched_writers() < 1) return false;
    return true;
  }

  int i;
  NodeCore core;
  PoseReader odom;
  PoseInput input;  // the binding's frame check and odometry origin
  bool origin_published = false;  // world → odom on /tf_static
  std::vector<Reader<wire::Broadcast>> heard;
  Writer<wire::Broadcast> own;
  CmdVelWriter cmd;
  std::optional<Writer<wire::Ready>> ready;
  std::string name;
  std::uint32_t out_degree = 0;
  std::optional<HeadingUnwrapper> unwrap;
  double offset_sum = 0.0;
  // Sim time: the answer to the clock (Ready), what was last sent and when a gather began.
  std::optional<std::chrono::steady_clock::time_point> holding_since;
  std::chrono::steady_clock::time_point ready_sent_at{};
  wire::Ready last_ready;
  bool hold_expired_counted = false;
  NodeProcessReport report;
};

/// The node that owns robot j's broadcast (0: the leader's), as ros_discovery_info names it.
std::string owner_node(const TopicNames& topics, int j) {
  return j == 0 ? std::string("/") + kLeaderNodeName : topics.ros_namespace(j) + "/" + kNodeName;
}

void log_event(const NodeEvent& e, int i, const Scenario& s, const std::function<void(const std::string&)>& say) {
  switch (e.kind) {
    case NodeEvent::Kind::stale:
      say(fmt::format("robot {}: t = {:.3f} s: in-neighbour {} silent for more than {} s: left out of the sums", i,
                      e.t_s, e.neighbour, s.runtime.stale_after(s.controller.period_s)));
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


/// What a host waits for after a turn.
struct HostWait {
  enum class Kind { first_clock, sim_messages, odometry, until, messages, done } kind = Kind::done;
  std::int64_t due_ns = 0;           // until, messages: the instant on the system clock
  HostedRobot* awaiting = nullptr;   // odometry: the robot that has had none yet
  std::chrono::nanoseconds timeout{};  // sim_messages
};

}  // namespace

std::vector<NodeProcessReport> run_nodes(const Participant& participant, const Scenario& s,
                                         const NodeProcessOptions& o, void (*log)(const std::string&)) {
  const RosBindings bindings = o.bindings ? *o.bindings : resolve_ros_bindings(s, {o.robot_prefix, o.cmd_vel});
  const TopicNames topics = bindings.topics();
  std::vector<std::unique_ptr<HostedRobot>> robots;
  for (int i : o.robots)
    robots.push_back(std::make_unique<HostedRobot>(participant, s, i, o, topics, bindings.robot(i)));
  for (const auto& [i, origin] : o.odom_origins)
    for (auto& h : robots)
      if (h->i == i) h->input.set_origin(origin);
  auto reports = [&] {
    std::vector<NodeProcessReport> out;
    for (auto& h : robots) out.push_back(h->report);
    return out;
  };
  auto say = [&](const std::string& line) {
    if (log) log(line);
  };

  // Who writes on the broadcasts its robots read (runtime/foreign_writers.hpp).
  ForeignWriterWatch foreign(participant);
  for (const auto& h : robots)
    for (std::size_t e = 0; e < h->heard.size(); ++e) {  // heard[e]: the e-th in-neighbour's
      const int j = s.graph.in_neighbours(h->i)[e].j;
      foreign.watch(h->heard[e].handle(), h->heard[e].topic(), j, owner_node(topics, j), WatchedKind::broadcast);
    }
  auto report_foreign = [&] {
    for (const ForeignWriter& f : foreign.poll()) {
      say(foreign_writer_line(f));
      for (auto& h : robots)
        for (const auto& r : h->heard) h->report.foreign_writers += r.topic() == f.topic ? 1 : 0;
    }
  };

  OriginListener origin_listener(participant);
  FleetClock clock(participant, o.clock);
  // The host wakes for its robots' in-neighbours' broadcasts, the clock and what they have
  // due — not for each odometry message (100 Hz): a robot uses one per sample and takes them
  // when the host wakes. On a 2-core machine with 20 nodes those wake-ups were most of the CPU
  // at each t_k.
  WaitSet waitset(participant);
  for (const auto& h : robots)
    for (const auto& r : h->heard) waitset.attach(r);
  clock.attach_to(waitset);

  // Up: each robot's topics exist and it waits for the origin. Said once per robot, kept
  // (transient-local) for a launch that subscribes later; `cotrack launch` starts the leader
  // only once every node has said it (runtime/launch.hpp).
  std::vector<Writer<wire::Ready>> started;
  for (const auto& h : robots) {
    started.emplace_back(participant, topics.started(h->i), QosProfile::started());
    wire::Ready up;
    up.header.stamp = time_from_nanoseconds(system_now_ns());
    up.header.frame_id = h->name;
    up.robot_id = h->i;
    started.back().write(up);
  }

  // In ROS 2's graph and TF (runtime/ros_graph.hpp, runtime/tf.hpp): a node per hosted robot,
  // /<namespace>/cotrack_node, with its endpoints; what the process shares (the origin, the
  // clock, /tf_static) under the first. And world → <odom frame> per robot whose pose is
  // odometry, static, once its origin is known (given, or fixed from its first odometry:
  // runtime/ros_bindings.hpp), all of them in one message as tf2's static broadcaster does,
  // stamped with the fleet clock's now (0 under sim time before a /clock), so never in the
  // future. Transient-local: a viewer that joins later gets them.
  RosGraph graph(participant);
  TfWriter tf_static(participant, TfWriter::Kind::static_);
  for (std::size_t r = 0; r < robots.size(); ++r) {
    const HostedRobot& h = *robots[r];
    const std::size_t node = graph.add_node(topics.ros_namespace(h.i), kNodeName);
    graph.add_reader(node, h.odom.handle());
    for (const auto& nb : h.heard) graph.add_reader(node, nb.handle());
    graph.add_writer(node, h.own.handle());
    graph.add_writer(node, h.cmd.handle());
    if (h.ready) graph.add_writer(node, h.ready->handle());
    graph.add_writer(node, started[r].handle());
    if (r == 0) {
      graph.add_reader(node, origin_listener.handle());
      if (clock.handle()) graph.add_reader(node, clock.handle());
      graph.add_writer(node, tf_static.handle());
    }
  }
  graph.publish();
  auto publish_origins = [&] {
    bool news = false;
    for (const auto& h : robots) news = news || (h->input.origin() && !h->origin_published);
    if (!news) return;
    const wire::Time stamp = time_from_nanoseconds(clock.now_ns().value_or(0));
    wire::TFMessage statics;
    for (auto& h : robots)
      if (const std::optional<Pose>& origin = h->input.origin()) {
        if (!h->origin_published)
          say(fmt::format("robot {}: {} stands in the world at ({:.17g}, {:.17g}, {:.17g})", h->i,
                          h->input.binding().pose_frame, origin->x, origin->y, origin->theta));
        statics.transforms.push_back(planar_transform(*origin, stamp, kWorldFrame, h->input.binding().pose_frame));
        h->origin_published = true;
      }
    tf_static.write(statics);
  };
  publish_origins();

  std::optional<TimeOrigin> origin;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::nanoseconds(nanoseconds_from_seconds(o.origin_wait_s));
  while (!origin && !stop_requested()) {
    origin = origin_listener.wait(std::chrono::milliseconds(100));
    report_foreign();  // a stranger already there is said before the fleet starts
    if (!origin && std::chrono::steady_clock::now() > give_up) {
      for (auto& h : robots) h->report.origin_missing = true;
      return reports();
    }
  }
  if (!origin) return reports();
  for (const auto& h : robots)
    say(fmt::format("robot {}: t = 0 at {} ns; {} in-neighbour(s)", h->i, origin->ns, h->heard.size()));
  // Connected before the first sample (at most connect_wait_s): a writer and a reader that DDS
  // discovery has not matched yet lose what is sent, and the first gathers would wait in vain.
  {
    auto connected = [&] {
      return std::all_of(robots.begin(), robots.end(), [](const auto& h) { return h->connected(); });
    };
    const auto limit = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.connect_wait_s);
    while (!connected() && !stop_requested() && std::chrono::steady_clock::now() < limit) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      report_foreign();
    }
    for (const auto& h : robots)
      if (!h->connected())
        say(fmt::format("robot {}: not every neighbour or its base is on the network after {} s; going on", h->i,
                        o.connect_wait_s));
  }
  auto seconds = [&](std::int64_t ns) { return 1e-9 * static_cast<double>(ns - origin->ns); };
  // Before the start each base is told to stand still: what it does anyway until its first
  // command, said once, so that the first delivery on the cmd_vel link — which costs ms more
  // than the later ones on a fresh link — is not the first command's, at t_0.
  if (o.clock == ClockSource::system && seconds(system_now_ns()) < 0)
    for (const auto& h : robots) h->cmd.write(Velocity{}, time_from_nanoseconds(system_now_ns()));

  // The heading is unwrapped from the first odometry on; its branch is the scenario's choice:
  // as is, or nearest the leader's heading θ0(t) at that first odometry — θ0(0) for a node that
  // starts with the fleet, the fleet's current turn for one restarted later (the leader has
  // turned ∫ω0 since, possibly many times 2π, and its robots with it).
  auto unwrapper_for = [&](double t_first_s) {
    if (s.runtime.initial_branch != InitialBranch::nearest_leader) return HeadingUnwrapper();
    const Pose& start = s.leader.initial_pose();
    if (t_first_s <= 0) return HeadingUnwrapper(start.theta);
    return HeadingUnwrapper(advance_along_leader(s.leader, start, 0.0, t_first_s).theta);
  };
  using WallClock = std::chrono::steady_clock;
  const auto hold_limit = std::chrono::nanoseconds(nanoseconds_from_seconds(o.lockstep_hold_s));
  auto answer_clock = [&](HostedRobot& h, std::int64_t now_ns, double now_s) {
    const NodeCore& core = h.core;
    const auto wall = WallClock::now();
    // The clock stands at t_k until the sample's messages are in (and, for a node that just
    // started, until its first odometry is), for at most hold_limit of wall time.
    if ((core.gathering() && core.awaiting_from_network() > 0) || core.awaiting_odometry(now_s)) {
      if (!h.holding_since) h.holding_since = wall, h.hold_expired_counted = false;
      if (wall - *h.holding_since < hold_limit) return;
      if (!h.hold_expired_counted) ++h.report.holds_expired, h.hold_expired_counted = true;
    } else {
      h.holding_since.reset();
    }
    wire::Ready r;
    r.header = {time_from_nanoseconds(now_ns), h.name};
    r.robot_id = h.i;
    const std::int64_t until = std::max(origin->ns + nanoseconds_from_seconds(core.next_wakeup_s()), now_ns + 1);
    r.until = time_from_nanoseconds(until);
    r.commands = core.stats().commands;
    const bool changed =
        nanoseconds_of(r.until) != nanoseconds_of(h.last_ready.until) || r.commands != h.last_ready.commands;
    // Repeated now and then, for a simulator that (re)started after the last one.
    if (!changed && wall - h.ready_sent_at < std::chrono::milliseconds(200)) return;
    // Once written, the clock may move to `until` without this node: its peers elsewhere can be
    // there, and broadcast from there, before this node's clock messages arrive. Across network
    // namespaces one did: a node whose first answer said t_0 still read t_0 − 0.6 s when its
    // in-neighbours' broadcasts of sample 0 came, and refused them as ahead of its clock.
    h.core.clock_may_reach(seconds(until));
    h.ready->write(r);
    ++h.report.ready_sent;
    h.last_ready = r;
    h.ready_sent_at = wall;
  };
  // What robot h does at clock time now, in two halves: it takes its odometry and broadcasts
  // and polls its core (sense: where its sample is taken), then sends what is due, answers the
  // clock and logs its events (act).
  auto sense = [&](HostedRobot& h, std::int64_t now_ns) {
    const double t = seconds(now_ns);
    for (const HeardPose& p : h.odom.take()) {
      const double stamp_s = seconds(p.stamp_ns);
      const PoseInput::Result in = h.input.take(p.frame, p.pose, stamp_s);
      const RosBinding& b = h.input.binding();
      if (in.verdict == PoseInput::Verdict::wrong_frame) {
        if (h.input.wrong_frames() == 1)
          say(fmt::format("robot {}: refused a pose on {} in frame '{}': expected '{}' (pose.frame); every such "
                          "message is refused and counted",
                          h.i, b.pose_topic, p.frame, b.pose_frame));
        continue;
      }
      if (in.verdict == PoseInput::Verdict::no_origin) {
        if (h.input.without_origin() == 1)
          say(fmt::format("robot {}: odometry on {} after t_0 and no origin of {} known: not used (give "
                          "ros.odom_origin, or --odom-origin to a restarted node)",
                          h.i, b.pose_topic, b.pose_frame));
        continue;
      }
      if (!h.unwrap) h.unwrap = unwrapper_for(stamp_s);
      h.core.on_odometry(stamp_s, {in.world.x, in.world.y, h.unwrap->feed(in.world.theta)}, t);
    }
    for (auto& r : h.heard)
      for (const Received<wire::Broadcast>& m : r.take()) {
        if (!s.runtime.accept_foreign && !foreign.accepts(r.handle(), m.publication_handle)) {
          ++h.report.refused_foreign;
          continue;
        }
        const double sent = seconds(nanoseconds_of(m.message.header.stamp));
        h.offset_sum += t - sent;
        ++h.report.offset_samples;
        const double written = o.clock == ClockSource::system ? seconds(m.source_timestamp_ns) : NAN;
        h.core.on_broadcast(message_of(m.message.robot_id, m.message.k, sent, pose_of(m.message)), t, written);
      }
    return h.core.poll(t);
  };
  auto act = [&](HostedRobot& h, const NodeStep& out, std::int64_t now_ns) {
    // Stamped when sent, and never before the instant its pose is of: sample 0's, sent ahead
    // at the start (NodeCore), is stamped t_0.
    if (out.broadcast)
      h.own.write(broadcast_msg(h.i, out.broadcast->k, out.broadcast->pose,
                                time_from_nanoseconds(std::max(now_ns, origin->ns + nanoseconds_from_seconds(
                                                                                         out.broadcast->sent_at_s)))));
    if (out.command) h.cmd.write(*out.command, time_from_nanoseconds(now_ns));
    if (h.input.origin() && !h.origin_published) publish_origins();
    if (h.ready) answer_clock(h, now_ns, seconds(now_ns));
    for (const NodeEvent& e : h.core.take_events()) {
      h.report.events.push_back(e);
      log_event(e, h.i, s, say);
    }
  };

  struct Turn {
    std::int64_t now_ns;
    NodeStep step;
  };
  std::vector<Turn> turns(robots.size());
  // One turn of the host: what is due to every robot now, then what to wait for next.
  auto turn = [&]() -> HostWait {
    if (!clock.now_ns()) return {HostWait::Kind::first_clock};  // sim time before the first /clock: nothing is commanded
    // Every robot senses, then every robot acts: inputs first, outputs after, so no robot's
    // sample waits for the writes of the robots before it. Each reads the clock afresh: what
    // the host did for the robots before it is part of its lateness (its sampling jitter), as
    // another process's work would be. (A broadcast of a robot of this host is heard by its
    // co-hosted out-neighbours at the next turn, at once: Cyclone delivers it in memory and
    // wakes the wait set.)
    std::size_t sensed = 0;
    for (; sensed < robots.size(); ++sensed) {
      const std::int64_t now_ns = *clock.now_ns();
      if (o.duration_s && seconds(now_ns) > *o.duration_s) break;
      turns[sensed] = {now_ns, sense(*robots[sensed], now_ns)};
    }
    for (std::size_t r = 0; r < sensed; ++r) act(*robots[r], turns[r].step, turns[r].now_ns);
    report_foreign();  // after the outputs: a look at DDS's matches delays no command
    if (sensed < robots.size()) return {HostWait::Kind::done};  // past the duration
    // Sleep until the next thing due to any robot, or (in a gather, and under sim time) a
    // message.
    //
    // System clock, outside a gather: nothing a message could change is due before
    // next_wakeup — a broadcast that comes in meanwhile is of a sample already latched or of
    // one whose t_k is not yet reached, and is taken at the wake-up. So the host sleeps to the
    // absolute instant on the clock t_k is defined on (CLOCK_REALTIME, TIMER_ABSTIME): a
    // relative time-out computed from the clock read at the top of this iteration woke it
    // late by whatever the iteration had cost since (0.8 ms at p99 with 20 nodes on 2 cores),
    // and every broadcast of a late neighbour woke it for nothing. In a gather it waits on the
    // wait set, to the gather's end counted from a fresh reading of the clock.
    double next_s = HUGE_VAL;
    bool gathering = false, holding = false;
    HostedRobot* awaiting = nullptr;
    const double now_s = seconds(system_now_ns());
    for (auto& h : robots) {
      next_s = std::min(next_s, h->core.next_wakeup_s());
      gathering = gathering || h->core.gathering();
      holding = holding || h->holding_since.has_value();
      if (!awaiting && o.clock == ClockSource::system && h->core.awaiting_odometry(now_s)) awaiting = h.get();
    }
    const std::int64_t due_ns = origin->ns + nanoseconds_from_seconds(next_s);
    if (o.clock == ClockSource::sim)
      // Under sim time the clock moves with /clock messages, which wake the wait set; a held
      // gather wakes within 1 ms to check its wall limit.
      return {HostWait::Kind::sim_messages, 0, nullptr, std::chrono::milliseconds(holding ? 1 : 50)};
    if (awaiting) return {HostWait::Kind::odometry, 0, awaiting};  // no odometry yet: until it comes
    return {gathering ? HostWait::Kind::messages : HostWait::Kind::until, due_ns};
  };
  // Blocks for what a turn asked, outside the lock. Only the first control thread waits on
  // DDS (the wait set, a reader); the others sleep to the same instant on their own cores.
  auto wait_for = [&](const HostWait& w, bool first) {
    switch (w.kind) {
      case HostWait::Kind::first_clock:
        clock.wait_until(INT64_MIN + 1, std::chrono::milliseconds(100));
        break;
      case HostWait::Kind::sim_messages:
        waitset.wait(w.timeout);
        break;
      case HostWait::Kind::odometry:
        if (first) w.awaiting->odom.wait(std::chrono::milliseconds(1));
        else std::this_thread::sleep_for(std::chrono::milliseconds(1));
        break;
      case HostWait::Kind::until:
        clock.wait_until(w.due_ns, std::chrono::milliseconds(100));
        break;
      case HostWait::Kind::messages:
        if (const std::int64_t left_ns = w.due_ns - system_now_ns(); left_ns > 0) {
          if (first) waitset.wait(std::chrono::nanoseconds(std::min<std::int64_t>(left_ns, 100'000'000)));
          else clock.wait_until(w.due_ns, std::chrono::milliseconds(100));
        }
        break;
      case HostWait::Kind::done:
        break;
    }
  };

  // The control threads (runtime/control_threads.hpp): under the normal scheduler or
  // SCHED_FIFO, one or one per core, each taking the host's turn whenever it wakes.
  const std::size_t threads = control_thread_count(o.clock, o.control, allowed_cores().size());
  const ControlThreadsReport got = run_control_threads<HostWait>(
      threads, o.control,
      [&]() -> std::optional<HostWait> {
        if (stop_requested()) return std::nullopt;
        const HostWait w = turn();
        if (w.kind == HostWait::Kind::done) return std::nullopt;
        return w;
      },
      wait_for, [&](const std::string& line) { say(fmt::format("robot {}: {}", robot_list_text(o.robots), line)); });
  report_foreign();
  for (auto& h : robots) {
    h->report.realtime = got.realtime;
    h->report.control_threads = got.threads;
    h->report.sched_slice_s = got.sched_slice_s;
    h->report.pose_wrong_frame = h->input.wrong_frames();
    h->report.pose_without_origin = h->input.without_origin();
    h->report.odom_origin = h->input.origin();
    h->report.stats = h->core.stats();
    h->report.clock_offset_s =
        h->report.offset_samples ? h->offset_sum / static_cast<double>(h->report.offset_samples) : 0.0;
  }
  return reports();
}

void check_command_rate(double hz) {
  if (!(hz > 0) || !std::isfinite(hz) || hz > 10000)
    throw InputError({"--rate", 0, ""}, "expected a cmd_vel rate in (0, 10000] Hz");
}

std::string robot_list_text(const std::vector<int>& robots) {
  std::string out;
  for (std::size_t a = 0; a < robots.size();) {
    std::size_t b = a;
    while (b + 1 < robots.size() && robots[b + 1] == robots[b] + 1) ++b;
    if (!out.empty()) out += ",";
    out += b == a ? std::to_string(robots[a]) : fmt::format("{}-{}", robots[a], robots[b]);
    a = b + 1;
  }
  return out;
}

}  // namespace cotrack::runtime
