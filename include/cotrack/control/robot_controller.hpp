#pragma once
// One robot's controller, as it runs on the robot: the seam that the simulator and the network
// runtime call. The fleet engine runs the same seam for a whole fleet at once: the same latch
// table (latch_table.hpp), one row of which is this controller's mailbox, and the same law
// (laws.hpp) and HoldPolicy (below).
//
// Robot i samples at its own instants t_k (k = 0, 1, …). At t_k it
//
//   1. measures its offset-shifted pose (Remark 1) and broadcasts it (`broadcast_at`): the
//      message {sender i, index k, send time t_k, pose, (θ_i, x̃_i) of (Tr-01)};
//   2. latches its consensus feedback (`latch`) from the newest message of every in-neighbour
//      j that has arrived by then (`receive`, in any order, any time), with weights a_ij:
//
//          e_θi = Σ_j a_ij (θ_i − θ_j),   e_x̃i = Σ_j a_ij (x̃_i − x̃_j),
//          (Δv_i, Δω_i) = (−k_v e_x̃i, −k_ω e_θi)               — consensus_feedback(), laws.hpp
//
//      A neighbour it has not heard from yet, or whose newest message is older than
//      `stale_after_s`, is left out of the sums. What it holds per in-edge, and which of it
//      enters the sums, is its row of a LatchTable (latch_table.hpp): the only place that
//      rule is written;
//   3. until its next sample, commands (cont-000) ω_i(t) = Δω_i + ω_0(t), v_i(t) = Δv_i + v_0(t)
//      (`command`), or the naive hold with v_0, ω_0 frozen at t_k. The continuous law (cont-00)
//      is the same object latched at every instant.
//
// Kanayama's law (K2)/(K4), laws.hpp, runs through the same object: its only in-neighbour is
// the leader (node 0, the leader-to-all network that law needs), and the latch computes the
// errors (K1) of the robot's own measured shifted pose against the leader's latched pose
// instead of the consensus sums; `command` applies (K4) (sampled) or (K2) (latched at every
// instant, as the continuous law). Until it has heard the leader, a Kanayama robot has zero
// errors latched: it commands the reference velocities, as the paper's law does with no
// neighbour heard.
//
// With `compensate` set, each latched message is first advanced from its send time to t_k by
// the leader's known motion (the sender is assumed to have moved with v_0, ω_0 meanwhile):
// a delayed message then carries what the sender most likely is now, not what it was.
//
// The object never sees the fleet. With every message of instant t_k delivered before the
// latch (the ideal network), it computes exactly what the paper's law does, bit for bit: the
// in-neighbours are summed in the graph's order (j ascending), as Digraph stores them.

#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "cotrack/control/latch_table.hpp"
#include "cotrack/control/laws.hpp"
#include "cotrack/control/local_view.hpp"
#include "cotrack/control/trigger.hpp"
#include "cotrack/graph/digraph.hpp"
#include "cotrack/model/pose.hpp"

namespace cotrack {

/// What a node sends at its sample k: its offset-shifted pose (the leader's own pose for
/// node 0) and the two numbers the virtual errors need, computed once by the sender.
struct BroadcastMessage {
  int sender = 0;            ///< node id, 0 = leader
  std::int64_t k = 0;        ///< the sender's sample index
  double sent_at_s = 0.0;    ///< the sender's sampling instant (fleet time, seconds)
  Pose pose;                 ///< offset-shifted, as the sender measured it
  RobotBroadcast broadcast;  ///< (θ, x̃) of `pose`, (Tr-01)
};

/// The message of node `sender` at sample k, instant t, for its (measured, shifted) pose.
inline BroadcastMessage message_of(int sender, std::int64_t k, double t_s, const Pose& shifted) noexcept {
  return {sender, k, t_s, shifted, broadcast_of(shifted)};
}

/// How a law holds its command between samples — the one place the three laws differ.
class HoldPolicy {
 public:
  constexpr explicit HoldPolicy(Law law) noexcept : law_(law) {}
  constexpr Law law() const noexcept { return law_; }
  /// (cont-00), (K2): the feedback is re-latched at every instant, nothing is held.
  constexpr bool continuous() const noexcept { return law_ == Law::continuous || law_ == Law::kanayama; }
  /// Kanayama's laws: the latch is the tracking feedback of (K1), the command (K2)/(K4).
  constexpr bool tracks_reference() const noexcept { return is_kanayama(law_); }
  /// The naive hold freezes v_0, ω_0 at the sample as well.
  constexpr bool holds_leader() const noexcept { return law_ == Law::naive_hold; }
  /// The command at `now` from the feedback latched at the sample whose leader broadcast was
  /// `at_sample`: (cont-000) / (cont-00) use v_0(now), the naive hold v_0(t_k).
  Velocity command(const ConsensusFeedback& latched, const LeaderBroadcast& at_sample,
                   const LeaderBroadcast& now) const noexcept {
    return holds_leader() ? naive_hold_law(latched, at_sample) : sampled_law(latched, now);
  }
  /// (K4) / (K2): Kanayama's feedback latched at the sample with the reference velocities now.
  static Velocity command(const KanayamaFeedback& latched, const LeaderBroadcast& now) noexcept {
    return kanayama_law(latched, now);
  }

 private:
  Law law_;
};

/// Moves a shifted pose sent at t_from to t_to along the leader's motion (v_0, ω_0).
using MotionPredictor = std::function<Pose(const Pose& pose, double t_from_s, double t_to_s)>;

struct RobotControllerOptions {
  Law law = Law::sampled;
  Gains gains;
  KanayamaGains tracking;  ///< (K2)'s gains, used by Kanayama's laws only
  /// A neighbour whose newest message is older than this at a latch is left out of the sums
  /// until it speaks again (default: never).
  double stale_after_s = HUGE_VAL;
  /// Messages whose sample index differs from the robot's current one by more than this are
  /// ignored (a clock or sender gone wrong); default: any index.
  std::int64_t max_index_gap = INT64_MAX;
  /// Delay compensation; empty: none. Also the `leader` predictor of the trigger (T3):
  /// receivers advance what they hold exactly as the sender predicts it.
  MotionPredictor compensate;
  /// Event-triggered broadcasting (trigger.hpp); periodic by default. The `leader` predictor
  /// needs `compensate`.
  TriggerSpec trigger;
};

/// Why receive() took or refused a message.
enum class Receipt { accepted, superseded, not_in_neighbour, non_finite, index_out_of_range };

/// What the last latch used.
struct LatchRecord {
  std::int64_t k = -1;
  double t_s = 0.0;
  int heard = 0;                 ///< in-neighbours in the sums
  int left_out = 0;              ///< in-neighbours never heard, or stale
  double max_age_s = 0.0;        ///< oldest message latched: t_k − its send time
  double sum_age_s = 0.0;        ///< sum of the latched messages' ages
  std::vector<int> became_stale;  ///< senders that went stale at this latch
  std::vector<int> recovered;     ///< senders that spoke again after being stale
};

/// Counts over the controller's life.
struct ControllerCounters {
  std::uint64_t received = 0;     ///< messages accepted
  std::uint64_t ignored = 0;      ///< refused (not an in-neighbour, non-finite, index gap)
  std::uint64_t samples = 0;      ///< latches
  std::uint64_t latched_messages = 0;
  std::uint64_t broadcasts = 0;   ///< samples at which it put its broadcast on the network
  std::uint64_t suppressed = 0;   ///< samples at which the trigger (T1) kept it silent
  double sum_age_s = 0.0;         ///< over every latched message
  double max_age_s = 0.0;
};

class RobotController {
 public:
  /// Robot `id` ≥ 1 with its in-neighbours (j ascending, weights a_ij > 0).
  RobotController(int id, std::span<const InNeighbour> in_neighbours, RobotControllerOptions options);

  int id() const noexcept { return id_; }
  HoldPolicy hold() const noexcept { return hold_; }

  /// A message arrives. Kept if it is from an in-neighbour, finite, within the index gap and
  /// not older (by sample index) than the one already held from that sender.
  Receipt receive(const BroadcastMessage& message);

  /// Step 1 at sample k, instant t_k: records the robot's measured shifted pose and returns
  /// the message it broadcasts.
  const BroadcastMessage& broadcast_at(std::int64_t k, double t_k_s, const Pose& measured_shifted);

  /// Step 1b, after broadcast_at(): whether this sample's message goes on the network. Periodic:
  /// always. Threshold: at the first sample, and when (T1) holds against the prediction (T2)/(T3)
  /// from the last message sent; a message sent becomes the new basis of the prediction.
  bool decide_broadcast();

  /// Step 2: latches the feedback from what has arrived; `leader_at_sample` is (t_k, v_0(t_k),
  /// ω_0(t_k)). Call after broadcast_at() of the same sample.
  const LatchRecord& latch(const LeaderBroadcast& leader_at_sample);

  /// Step 3: the command at `now` (the leader's broadcast at that instant).
  Velocity command(const LeaderBroadcast& now) const noexcept {
    return hold_.tracks_reference() ? HoldPolicy::command(tracking_, now) : hold_.command(feedback_, held_, now);
  }

  /// The graph changed: the new in-neighbour list (j ascending). Messages already held from
  /// senders that stay are kept.
  void set_in_neighbours(std::span<const InNeighbour> in_neighbours);

  const ConsensusFeedback& feedback() const noexcept { return feedback_; }
  /// Kanayama's laws: the errors (K1) and the feedback of the last latch.
  const TrackingErrors& tracking_errors() const noexcept { return errors_; }
  const KanayamaFeedback& tracking_feedback() const noexcept { return tracking_; }
  const LatchRecord& last_latch() const noexcept { return record_; }
  const ControllerCounters& counters() const noexcept { return counters_; }
  /// The newest message held from in-neighbour j, if any.
  std::optional<BroadcastMessage> held_from(int j) const noexcept;
  std::span<const InNeighbour> in_neighbours() const noexcept { return neighbours_; }
  /// Whether node j is one of its in-neighbours.
  bool hears(int j) const noexcept { return edge_of(j) != kNoEdge; }
  /// Its row of the latch table: per in-edge (in_neighbours() order) what it holds.
  const LatchTable& mailbox() const noexcept { return mailbox_; }

 private:
  static constexpr std::size_t kNoEdge = static_cast<std::size_t>(-1);
  /// The index of in-neighbour j in in_neighbours() (and the mailbox), or kNoEdge.
  std::size_t edge_of(int j) const noexcept;

  int id_;
  HoldPolicy hold_;
  RobotControllerOptions options_;
  std::vector<InNeighbour> neighbours_;
  LatchTable mailbox_;                         // one row: an edge per in-neighbour, same order
  std::vector<ReceivedBroadcast> inbox_;       // the view's neighbours at the latch
  BroadcastMessage own_;
  std::optional<BroadcastMessage> last_sent_;  // the basis of its receivers' prediction
  ConsensusFeedback feedback_;
  TrackingErrors errors_;
  KanayamaFeedback tracking_;
  LeaderBroadcast held_;
  LatchRecord record_;
  ControllerCounters counters_;
};

}  // namespace cotrack
