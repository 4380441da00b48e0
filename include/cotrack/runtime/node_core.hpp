#pragma once
// What `cotrack node` does for robot i, without the transport: the per-robot controller
// (control/robot_controller.hpp) on a real network, where the broadcasts of instant t_k
// arrive after t_k, odometry comes at its own rate and anything may fall silent.
//
// One sample, end to end (docs/runtime.md):
//
//   t_k = k·T0           the node's clock passes t_k; its own pose at t_k is the odometry
//                        stamped t_k, or else the newest odometry advanced to t_k along its own
//                        last command (as applied by its base; odom_wait_s can make it wait for
//                        the odometry of t_k first)
//                        (advance_along_arc, model/arc.hpp: what its base did meanwhile);
//   t_k                  it broadcasts (k, t_k, shifted pose) — at the fleet's start, where
//                        every robot is at rest until its first command, sample 0's goes out
//                        start_lead_s ahead (its pose at t_0 is its pose then), so the first
//                        latch waits for no message: the base's first command, which takes the
//                        robot from rest to the law's speed, is not held back by a gather;
//   t_k … t_k + g        it gathers its in-neighbours' broadcasts of sample k, at most g
//                        (`runtime.gather`, default T0/10), and latches as soon as all are
//                        in — a neighbour whose message did not come in time is latched with
//                        the newest it has, and counted. It waits only for the neighbours it
//                        can expect: not for one already silent longer than `runtime.stale_after`;
//   latch … t_{k+1}      cmd_vel at the latch, then at the command rate: the latched feedback
//                        plus v0(t), ω0(t) evaluated afresh at every command (cont-000). A
//                        command falling due while the node gathers would carry sample k−1's
//                        feedback and be replaced at the latch: it is sent at the latch (one
//                        write less per node in the busiest instant, docs/runtime.md "Jitter").
//
// A broadcast of a sample the node has not reached yet (the leader's come T0/2 ahead of their
// instants; a neighbour may run ahead of a stalled node) is held until the node reaches it:
// no latch uses a pose from after its own t_k, as none does in the simulator.
//
// Latching the data of instant k, gathered, instead of whatever is there at t_k, is what
// keeps the network loop close to the paper's: data one sample old costs, at the paper's
// 4 m/s, about a metre of formation error (docs/robustness.md).
//
// Plausibility (runtime/plausibility.hpp): a broadcast of a sample more than one period ahead
// of the fleet's clock as the node knows it, or whose position jumps farther than its sender's
// drive could have taken it since its last one, is refused and counted (refused_ahead,
// refused_jump). Under a lockstep clock the node knows more than the clock it last read: the
// simulator moves the clock up to the `until` of the node's answer without it, so its peers
// may already be there (clock_may_reach).
//
// Faults: a message whose numbers are finite but absurd — a position beyond kAbsurdPosition_m
// (10⁷ m) or a heading beyond kAbsurdHeading_rad (10⁹ rad, 1.6·10⁸ turns) — is ignored and
// counted like a non-finite one: the law's sums of such numbers would command 10³⁰⁸ m/s. A
// neighbour silent longer than `runtime.stale_after` (3·T0) is left out of the sums
// until it speaks again (an event at each change); a node that hears none of its
// in-neighbours reports that it lost its path to the leader; without odometry for
// `runtime.odom_timeout` it commands zero velocity (a safe stop) and says so. A node started
// late (or restarted) joins at the next sample of the fleet's clock.
//
// Messages can be dropped and delayed at the receive step by the simulator's own channel
// (sim/channel.hpp), seeded, so a network test reproduces a loss study.

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "cotrack/control/delivery_queue.hpp"
#include "cotrack/control/robot_controller.hpp"
#include "cotrack/runtime/plausibility.hpp"
#include "cotrack/sim/channel.hpp"
#include "cotrack/sim/sampling_grid.hpp"
#include "cotrack/sim/scenario.hpp"

namespace cotrack {

/// Bounds beyond which a received pose is not a robot's (see the faults above).
inline constexpr double kAbsurdPosition_m = 1e7;
inline constexpr double kAbsurdHeading_rad = 1e9;

struct NodeOptions {
  double command_rate_hz = 50.0;
  /// Seeded loss and delay applied to every broadcast as it is received (off by default).
  NetworkSpec receive_channel;
  std::uint64_t seed = 0;
  /// Broadcasts whose sample index differs from the node's by more are ignored.
  std::int64_t max_index_gap = 1000;
  /// At t_k, the longest the node waits for its own odometry stamped t_k before it advances the
  /// newest older one along its last command (default 0: it advances at once — exact while the
  /// base applied that command, and no wait delays its broadcast).
  double odom_wait_s = 0.0;
  /// The fleet's start: a node that has not commanded its base yet (so the robot is at rest,
  /// and its pose at t_0 = 0 is its pose now) sends its broadcast of sample 0 this long before
  /// t_0, stamped t_0, so that at t_0 its out-neighbours hold it and latch at once. 0: at t_0,
  /// as every later sample (the default; a lockstep clock has no lag to save).
  double start_lead_s = 0.0;
  /// A gather gives the network `runtime.gather` of the node's own running time: a node that
  /// sees its gather's deadline more than this late (its process, or the whole machine, was not
  /// running — and neither were the threads that deliver its messages) waits once more, for as
  /// long as it was late, at most one gather, for the messages still missing. 0: off (the
  /// default; under a lockstep clock no wake-up is late).
  double late_wake_s = 0.0;
};

/// Something a node says once per change.
struct NodeEvent {
  enum class Kind { stale, recovered, lost_path, regained_path, odom_timeout, odom_back, skipped_samples };
  Kind kind;
  double t_s = 0.0;
  int neighbour = 0;   ///< for stale / recovered
  std::int64_t count = 0;  ///< for skipped_samples
};
const char* event_name(NodeEvent::Kind kind);

/// What the node must do after a poll().
struct NodeStep {
  std::optional<BroadcastMessage> broadcast;  ///< publish on its broadcast topic
  std::optional<Velocity> command;            ///< publish on cmd_vel
  bool latched = false;
};

struct NodeStats {
  std::uint64_t samples = 0;          ///< latches
  std::uint64_t gathered_all = 0;     ///< latches at which every in-neighbour's sample k was in
  std::uint64_t missed = 0;           ///< in-neighbour messages of sample k not in by the latch
  /// The same, per in-neighbour (j, count), in the order of the graph's in-edges (0: the leader).
  std::vector<std::pair<int, std::uint64_t>> missed_by_neighbour;
  std::uint64_t dropped = 0;          ///< dropped by the receive-step channel
  std::uint64_t ignored = 0;          ///< refused (not an in-neighbour, non-finite or absurd numbers, …)
  /// Refused as implausible (runtime/plausibility.hpp): a sample index more than one period
  /// ahead of the node's clock, a position farther than its sender could have driven.
  std::uint64_t refused_ahead = 0;
  std::uint64_t refused_jump = 0;
  std::uint64_t received = 0;
  std::uint64_t commands = 0;
  std::uint64_t safe_stops = 0;       ///< zero commands for want of odometry
  std::uint64_t own_pose_advanced = 0;  ///< samples without odometry stamped t_k
  std::vector<double> latch_lag_s;    ///< latch time − t_k
  std::vector<double> sample_jitter_s;  ///< time the node first saw its clock past t_k, − t_k
  std::vector<double> odom_to_command_s;  ///< arrival of the odometry a sample used → the cmd_vel of that latch
  /// A broadcast of sample k that reached the node after it had latched k (so it was counted
  /// missed): when its sender wrote it, − t_k (on the system clock; not known under sim time).
  std::vector<double> late_written_s;
  std::uint64_t late_arrivals = 0;  ///< how many such broadcasts came
  /// Gathers given back the time the node was late to their deadline (NodeOptions::late_wake_s).
  std::uint64_t gathers_extended = 0;
  bool sample_0_sent_ahead = false;   ///< its broadcast of sample 0 went out before t_0 (start_lead_s)
  /// How long its first latch waited for messages after the node saw its clock past that t_k
  /// (latch lag − sampling jitter of that sample); negative before the first latch.
  double first_latch_wait_s = -1.0;
};

class NodeCore {
 public:
  NodeCore(const Scenario& scenario, int robot, NodeOptions options = {});

  int robot() const noexcept { return robot_; }
  /// Odometry: world pose with the heading already unwrapped, stamped on the fleet's clock.
  void on_odometry(double stamp_s, const Pose& world, double now_s);
  /// A broadcast as it arrives (the leader's is sender 0); `written_s`, when known, is when its
  /// sender wrote it on the fleet's clock (the DDS source timestamp).
  void on_broadcast(const BroadcastMessage& message, double now_s, double written_s = NAN);
  /// Does what is due at `now` (the fleet's clock).
  NodeStep poll(double now_s);
  /// Lockstep sim time: the fleet's clock may already read `t_s`, though this node has not
  /// heard it yet — its answer to the simulator said nothing is due to it before `t_s`, and the
  /// simulator moves the clock that far without waiting for it (runtime/plant.hpp). Its
  /// in-neighbours, on other machines, may then broadcast samples up to `t_s` before this
  /// node's clock messages arrive, and the ahead rule judges a broadcast against the later of
  /// `t_s` and the node's own clock. Only ever moves forward.
  void clock_may_reach(double t_s) noexcept;
  /// When poll() should next be called at the latest.
  double next_wakeup_s() const noexcept;
  /// Between its broadcast of a sample and the latch: waiting for its in-neighbours' messages.
  bool gathering() const noexcept { return gathering_; }
  /// While gathering: the expected in-neighbours of this sample whose message has not reached
  /// the receive step at all (one the seeded channel dropped or delayed has). Under a lockstep
  /// clock the process holds the clock for these only: they are still on the network.
  int awaiting_from_network() const;
  /// A sample is due at `now` and the node waits for its own odometry of t_k: none has come
  /// yet (a node that just started), or the newest is older than t_k and odom_wait_s has not
  /// passed.
  bool awaiting_odometry(double now_s) const noexcept;

  const NodeStats& stats() const noexcept { return stats_; }
  /// Events since the last call.
  std::vector<NodeEvent> take_events() { return std::exchange(events_, {}); }
  const RobotController& controller() const noexcept { return controller_; }
  double period_s() const noexcept { return period_; }

 private:
  struct Odometry {
    double stamp_s;
    Pose world;
    double arrived_s;
  };
  Pose own_pose_at(double t_k);
  double sample_time(std::int64_t k) const { return cotrack::sample_time(static_cast<std::size_t>(k), period_); }
  LeaderBroadcast leader_at(double t) const { return {t, leader_.v0(t), leader_.omega0(t)}; }
  void latch(double now_s);
  /// Sample 0's broadcast is still to go out ahead of t_0 (NodeOptions::start_lead_s) …
  bool sample_0_ahead_pending() const noexcept;
  /// … and goes out at `now`: in [−start_lead_s, 0), with odometry to take the pose from.
  bool sample_0_ahead_due(double now_s) const noexcept;
  /// Hands an arrived message to the controller and counts the receipt — or, of a sample not
  /// reached yet, holds it in ahead_ until it is.
  void deliver(const BroadcastMessage& message);
  /// Delivers the held messages of the samples reached (next_k_ and before), in sample order.
  void release_reached_samples();
  /// In-neighbours whose broadcast of the current sample has not arrived; with
  /// `expected_only`, only those still expected (heard within stale_after, or not heard yet
  /// while the node has run for less than stale_after).
  int missing_of_current_sample(bool expected_only = false) const;
  /// Whether the broadcast of the current sample on in-edge e (the controller's in-neighbour
  /// order) has not arrived.
  bool missing_from(std::size_t e) const;
  /// Whether the in-neighbour of in-edge e is expected to speak at this sample: by the latch's
  /// staleness rule (control/latch_table.hpp), heard within stale_after, or not heard yet while
  /// the node has run for less than stale_after.
  bool expected(std::size_t e) const;

  const LeaderReference leader_;
  int robot_;
  Offset offset_;
  double period_, gather_, odom_timeout_, command_period_;
  std::optional<DriveSpec> drive_;
  double stale_after_;
  NodeOptions options_;
  RobotController controller_;
  runtime::BroadcastPlausibility plausibility_;
  Channel channel_;
  std::deque<Odometry> odometry_;
  DeliveryQueue<BroadcastMessage> pending_;  // delayed by the receive-step channel
  std::vector<BroadcastMessage> ahead_;  // arrived, of samples after next_k_
  std::optional<std::int64_t> next_k_;
  std::vector<std::pair<int, std::int64_t>> seen_k_;  // per in-neighbour: newest k at the receive step
  bool gathering_ = false;
  double gather_until_ = 0.0;
  bool gather_extended_ = false;  // this sample's gather was given back a late wake-up
  bool latched_once_ = false;
  bool sent_sample_0_ahead_ = false;  // the broadcast of sample 0 went out before t_0
  double first_sample_s_ = HUGE_VAL;  // t_k of the first sample this node took
  double last_poll_s_ = -HUGE_VAL;
  double clock_may_reach_s_ = -HUGE_VAL;  // lockstep: how far the fleet's clock may be (clock_may_reach)
  std::int64_t jitter_seen_k_ = -1;   // the sample whose jitter is recorded
  bool lost_path_ = false;
  bool stopped_ = false;
  double next_command_s_ = 0.0;
  Velocity last_command_;  // as its base applies it (saturated by its drive, if any)
  double used_odom_arrival_s_ = 0.0;  // arrival of the odometry the current sample used
  double last_odom_arrival_s_ = -HUGE_VAL;
  NodeStats stats_;
  std::vector<NodeEvent> events_;
};

}  // namespace cotrack
