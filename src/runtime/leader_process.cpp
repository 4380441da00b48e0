#include "cotrack/runtime/leader_process.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <thread>
#include <vector>

#include "cotrack/error.hpp"
#include "cotrack/runtime/control_threads.hpp"
#include "cotrack/runtime/conversions.hpp"
#include "cotrack/runtime/domain.hpp"
#include "cotrack/runtime/quantile.hpp"
#include "cotrack/runtime/ros_graph.hpp"
#include "cotrack/runtime/stop.hpp"
#include "cotrack/runtime/tf.hpp"
#include "cotrack/sim/leader_track.hpp"

namespace cotrack::runtime {
namespace {

constexpr std::int64_t kNsPerS = 1'000'000'000;
/// Without a duration, the leader runs until stopped: its stepper gets a horizon no run reaches.
constexpr double kEndlessHorizonS = 1e9;
/// Sim time: the longest the leader waits at t_0 for its odometry's readers to acknowledge it
/// (wall time). Below the lockstep hold of a node (NodeProcessOptions::lockstep_hold_s, 0.5 s):
/// the robot pinned to the leader holds the clock at t_1 that long for the leader's next
/// sample, which the leader sends after this wait. Ten times the 18–45 ms measured.
constexpr double kOdometryAckWaitS = 0.4;

std::int64_t round_up_to_second(std::int64_t ns) {
  const std::int64_t r = ns % kNsPerS;
  return r == 0 ? ns : ns + (r > 0 ? kNsPerS - r : -r);
}

}  // namespace

void validate(const LeaderOptions& o, const Scenario& s) {
  if (!(o.start_delay_s >= 0) || !(o.start_delay_s <= 3600))
    throw InputError({"--start-delay", 0, ""}, "expected seconds in [0, 3600]");
  if (o.duration_s && (!(*o.duration_s > 0) || !std::isfinite(*o.duration_s)))
    throw InputError({"--duration", 0, ""}, "expected a positive number of seconds");
  if (!(o.subscriber_wait_s >= 0) || !(o.subscriber_wait_s <= 3600))
    throw InputError({"--subscriber-wait", 0, ""}, "expected seconds in [0, 3600]");
  if (!(o.clock_wait_s > 0) || !std::isfinite(o.clock_wait_s))
    throw InputError({"--clock-wait", 0, ""}, "expected a positive number of seconds");
  if (!(s.controller.period_s > 0))
    throw InputError({s.source, 0, "controller.period"}, "the leader needs a positive sampling period");
  check_rt_priority(o.control.rt_priority);
  check_control_threads(o.control.threads);
  check_sched_slice(o.control.sched_slice_s);
}

LeaderReport run_leader(const Participant& participant, const Scenario& scenario, const LeaderOptions& options,
                        void (*on_origin)(const TimeOrigin&), void (*on_refused)(const std::string&)) {
  validate(options, scenario);
  LeaderReport report;
  FleetClock clock(participant, options.clock);
  Writer<wire::Broadcast> broadcast(participant, TopicNames::leader_broadcast(), QosProfile::broadcast());
  Writer<wire::Odometry> odom(participant, TopicNames::leader_odom(), QosProfile::leader_odometry());
  TfWriter tf(participant, TfWriter::Kind::dynamic);
  RosGraph graph(participant);  // /cotrack_leader in ROS 2's graph (runtime/ros_graph.hpp)
  const std::size_t node = graph.add_node("/", kLeaderNodeName);
  graph.add_writer(node, broadcast.handle());
  graph.add_writer(node, odom.handle());
  graph.add_writer(node, tf.handle());
  if (clock.handle()) graph.add_reader(node, clock.handle());
  graph.publish();

  // The subscribers: the robots pinned to the leader, and the viewers it was told of.
  std::uint32_t pinned = 0;
  for (int i = 1; i <= scenario.num_robots(); ++i)
    for (const InNeighbour& nb : scenario.graph.in_neighbours(i)) pinned += nb.j == 0 ? 1 : 0;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(options.subscriber_wait_s);
  while (options.subscriber_wait_s > 0 && !stop_requested() && (broadcast.matched_readers() < pinned || odom.matched_readers() < options.odom_readers)) {
    if (std::chrono::steady_clock::now() > give_up) {
      report.subscribers_missing = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  // The origin: now on the fleet's clock (under sim time: the first /clock heard) plus the delay.
  std::optional<std::int64_t> now = clock.now_ns();
  if (!now) now = clock.wait_until(INT64_MIN + 1, std::chrono::nanoseconds(nanoseconds_from_seconds(options.clock_wait_s)));
  if (!now) {
    report.clock_missing = !stop_requested();
    return report;
  }
  report.origin = {round_up_to_second(*now + nanoseconds_from_seconds(options.start_delay_s)), options.clock};
  const OriginAnnouncer announcer(participant, report.origin);
  graph.add_writer(node, announcer.handle());
  graph.publish();
  if (on_origin) on_origin(report.origin);

  const double T0 = scenario.controller.period_s;
  const LeaderStepper stepper(scenario.leader, T0, options.duration_s.value_or(kEndlessHorizonS));
  LeaderInterval current = stepper.first();
  LeaderInterval next;
  auto instant_of = [&](std::size_t k) { return report.origin.ns + nanoseconds_from_seconds(stepper.time(k)); };
  // When sample k goes out: on the system clock T0/2 before t_k, stamped t_k. The leader is a
  // reference whose pose at t_k is known before t_k, so a robot pinned to it holds the sample
  // when its own t_k comes (NodeCore holds a sample it has not reached), its gather never waits
  // for the leader, and the leader's wake-ups fall midway between the sampling instants, where
  // they take no core from the nodes' at t_k. Under sim time the clock jumps to t_k: at t_k.
  const std::int64_t lead_ns = options.clock == ClockSource::system ? nanoseconds_from_seconds(T0 / 2) : 0;
  auto due_of = [&](std::size_t k) { return instant_of(k) - lead_ns; };
  // world → leader/base_link on /tf, stamped t_k but sent only once the clock has reached
  // t_k: a sample that went out T0/2 early waits for the next turn (a TF from the future is
  // an error for tf2's listeners). Under sim time t_k has been reached when it goes out.
  struct PendingTf {
    Pose pose;
    std::int64_t t_ns;
  };
  std::optional<PendingTf> pending_tf;
  auto send_tf = [&](const PendingTf& p) {
    tf.write(wire::TFMessage{{planar_transform(p.pose, time_from_nanoseconds(p.t_ns), kWorldFrame, kLeaderBaseFrame)}});
  };
  auto flush_tf = [&](std::int64_t now_ns) {
    if (pending_tf && pending_tf->t_ns <= now_ns) {
      send_tf(*pending_tf);
      pending_tf.reset();
    }
  };
  // Under sim time, at t_0: its odometry's readers matched on their side too. The wait above
  // counts the leader's side of each match only, and a reader drops what a writer it has not
  // matched yet sends: across network namespaces the launch's recorder matched 18–45 ms after
  // the leader, when the lockstep clock had run 0.5–1.4 s past t_0 (wall time the clock does
  // not wait for the leader), and lost the leader's first odometry. So after writing the
  // odometry of t_0 the leader waits, at most kOdometryAckWaitS, until every reliable reader
  // has acknowledged it, which a reader does only once it has matched the leader; the
  // odometry is transient-local (QosProfile::leader_odometry), so one that matched after the
  // write still receives it. On the system clock the start delay is that time, in wall time.
  const bool handshake = options.clock == ClockSource::sim && options.odom_readers > 0;
  auto await_odometry_readers = [&] {
    const auto began = std::chrono::steady_clock::now();
    const auto limit = began + std::chrono::duration<double>(kOdometryAckWaitS);
    while (!stop_requested() && !odom.wait_for_acks(std::chrono::milliseconds(50)))
      if (std::chrono::steady_clock::now() > limit) {
        report.odometry_unacknowledged = true;
        break;
      }
    report.odometry_ack_wait_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
  };
  std::int64_t target = due_of(current.k);
  // A simulator that dies or hangs stops the clock: the wait is bounded by clock_wait_s of
  // wall time without the clock moving, so the leader never outlives its clock silently.
  const auto stall_limit = std::chrono::duration<double>(options.clock_wait_s);
  std::optional<std::int64_t> seen = clock.now_ns();
  auto moved_at = std::chrono::steady_clock::now();
  std::vector<double> lateness_s;
  struct Until {
    std::int64_t ns;
  };
  // One turn: send sample k if the clock has reached its due instant, then wait for the next. Under
  // the lock of the control threads (runtime/control_threads.hpp): on the system clock two of
  // them, on two cores, sleep to each due instant and the first awake sends.
  auto turn = [&]() -> std::optional<Until> {
    if (stop_requested()) return std::nullopt;
    const std::optional<std::int64_t> reached = clock.now_ns();
    if (!reached || *reached < target) {
      if (reached != seen) {
        seen = reached;
        moved_at = std::chrono::steady_clock::now();
      } else if (std::chrono::steady_clock::now() - moved_at > stall_limit) {
        report.clock_stalled_ns = reached;
        return std::nullopt;
      }
      return Until{target};
    }
    const std::size_t k = current.k;
    const std::int64_t t_k = instant_of(k), sent_ns = *clock.now_ns();
    broadcast.write(broadcast_msg(0, static_cast<std::int64_t>(k), current.pose, time_from_nanoseconds(std::max(sent_ns, t_k))));
    odom.write(odometry_of(current.pose, {current.broadcast.v0, current.broadcast.omega0},
                           time_from_nanoseconds(t_k), "world", "leader"));
    if (k == 0 && handshake) await_odometry_readers();
    flush_tf(sent_ns);  // sample k − 1's, due since t_{k−1}
    pending_tf = PendingTf{current.pose, t_k};
    flush_tf(sent_ns);  // sample k's, when t_k is already here
    ++report.samples;
    const double lateness = 1e-9 * static_cast<double>(sent_ns - target);
    lateness_s.push_back(lateness);
    if (lateness > T0) ++report.late;
    if (k >= stepper.num_intervals()) return std::nullopt;
    stepper.advance(current, next);
    current = next;
    target = due_of(current.k);
    return Until{target};
  };
  auto wait = [&](const Until& u, bool) { clock.wait_until(u.ns, std::chrono::milliseconds(200)); };
  const std::size_t threads = control_thread_count(options.clock, options.control, allowed_cores().size());
  report.threads = run_control_threads<Until>(threads, options.control, turn, wait, [&](const std::string& line) {
    if (on_refused) on_refused(line);
  });
  // The last sample's TF at its stamp (at most T0/2 away), unless asked to stop.
  if (pending_tf && !stop_requested()) {
    const std::optional<std::int64_t> at =
        clock.wait_until(pending_tf->t_ns, std::chrono::nanoseconds(nanoseconds_from_seconds(T0)));
    if (at) flush_tf(*at);
  }
  report.worst_lateness_s = lateness_s.empty() ? 0.0 : *std::max_element(lateness_s.begin(), lateness_s.end());
  report.lateness_p50_s = quantile(lateness_s, 0.5);
  report.lateness_p99_s = quantile(lateness_s, 0.99);
  return report;
}

}  // namespace cotrack::runtime
