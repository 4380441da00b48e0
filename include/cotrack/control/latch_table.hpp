#pragma once
// The law's latch (cont-000): what a robot holds from each of its in-neighbours, and which of
// it enters the sums at its sample t_k. The one place the rule is written; RobotController
// keeps one robot's row of in-edges in a LatchTable, the fleet engine the rows of the whole
// fleet (CSR order), and a network node (runtime/node_core.hpp) reads its controller's.
//
// The rule, per in-edge j → i:
//
//   - receive: a message that has arrived (delivery_queue.hpp: arrived_by, equal arrivals in
//     send order) replaces the one held unless it is older by sample index (`supersedes`):
//     reordered messages never take the robot back in time. So at t_k the edge holds the
//     newest message of a sample ≤ k that has arrived, or else keeps the one it held;
//   - latch at t_k: an edge never heard is left out of the sums; so is one whose held message
//     is older than `stale_after_s` (`fresh`), until it speaks again. Each change of that
//     state is reported once (became stale, recovered).
//
// Storage is struct-of-arrays, one entry per in-edge: the broadcast (θ_j, x̃_j) held and its
// sample index are all the fleet engine's inner loop reads (24 bytes an edge); a table with
// message columns (RobotController's) keeps the held message's send time and pose too (for
// staleness, delay compensation and Kanayama's errors) and the stale flag.

#include <bit>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "cotrack/control/delivery_queue.hpp"
#include "cotrack/control/local_view.hpp"
#include "cotrack/model/pose.hpp"

namespace cotrack {

/// Whether a message of index `k_new` replaces one of index `k_held` on its edge: unless it is
/// older (the same index again is the same sample, repeated: it replaces).
constexpr bool supersedes(std::int64_t k_new, std::int64_t k_held) noexcept { return k_new >= k_held; }

/// Whether a message `age_s` old (t_k − its send time) still enters the sums.
constexpr bool fresh(double age_s, double stale_after_s) noexcept { return age_s <= stale_after_s; }

/// What latching one in-edge at t_k found.
struct EdgeLatch {
  enum class Change { none, became_stale, recovered };
  bool in_sums = false;  ///< heard and fresh
  double age_s = 0.0;    ///< t_k − the held message's send time (heard edges)
  Change change = Change::none;
};

class LatchTable {
 public:
  /// The index of an edge never heard: every index supersedes it.
  static constexpr std::int64_t kNotHeard = std::numeric_limits<std::int64_t>::min();

  enum class Columns {
    broadcast,  ///< the broadcast held and its index (the fleet engine)
    message,    ///< and the held message's send time, pose and stale flag (RobotController)
  };

  explicit LatchTable(std::size_t edges = 0, Columns columns = Columns::broadcast);

  std::size_t size() const noexcept { return k_.size(); }
  bool has_messages() const noexcept { return columns_ == Columns::message; }

  bool heard(std::size_t e) const noexcept { return k_[e] != kNotHeard; }
  /// The held message's sample index (kNotHeard: none yet).
  std::int64_t k(std::size_t e) const noexcept { return k_[e]; }
  const RobotBroadcast& broadcast(std::size_t e) const noexcept { return broadcast_[e]; }
  /// Message columns only.
  double sent_at_s(std::size_t e) const noexcept { return sent_at_s_[e]; }
  const Pose& pose(std::size_t e) const noexcept { return pose_[e]; }
  bool stale(std::size_t e) const noexcept { return stale_[e] != 0; }

  /// A message arrives on edge e (message columns): kept unless it is older than the one held.
  /// Returns whether it was kept.
  bool receive(std::size_t e, std::int64_t k, double sent_at_s, const Pose& pose, const RobotBroadcast& b) noexcept {
    if (!supersedes(k, k_[e])) return false;
    k_[e] = k, broadcast_[e] = b, sent_at_s_[e] = sent_at_s, pose_[e] = pose;
    return true;
  }

  /// The fleet engine's receive at its sample k, for a message of that sample — newer than any
  /// held, so it supersedes — kept where `delivered` is all ones and dropped where it is zero,
  /// without a branch (a 30 % loss is a branch the predictor misses a third of the time).
  void receive_current(std::size_t e, std::int64_t k, const RobotBroadcast& b, std::uint64_t delivered) noexcept {
    struct Bits {
      std::uint64_t a, b;
    };
    static_assert(sizeof(Bits) == sizeof(RobotBroadcast));
    const auto fresh_bits = std::bit_cast<Bits>(b);
    const auto held_bits = std::bit_cast<Bits>(broadcast_[e]);
    broadcast_[e] = std::bit_cast<RobotBroadcast>(
        Bits{(fresh_bits.a & delivered) | (held_bits.a & ~delivered), (fresh_bits.b & delivered) | (held_bits.b & ~delivered)});
    k_[e] = static_cast<std::int64_t>((static_cast<std::uint64_t>(k) & delivered) |
                                      (static_cast<std::uint64_t>(k_[e]) & ~delivered));
  }

  /// At the instant t_s, of the messages of samples [oldest, k] newer than the one held, the
  /// newest that has arrived by t_s (arrival_of(m), +inf if lost) becomes the held one
  /// (broadcast_of(m)): the same as receiving each as it arrives, for a receiver that only
  /// looks at its samples.
  template <class ArrivalOf, class BroadcastOf>
  void receive_newest_arrived(std::size_t e, std::int64_t k, std::int64_t oldest, double t_s, ArrivalOf&& arrival_of,
                              BroadcastOf&& broadcast_of) noexcept {
    for (std::int64_t m = k; m > k_[e] && m >= oldest; --m)
      if (arrived_by(arrival_of(m), t_s)) {
        broadcast_[e] = broadcast_of(m);
        k_[e] = m;
        return;
      }
  }

  /// Edge e at the latch of t_k (message columns): in the sums if heard and fresh; records the
  /// stale state and reports its change.
  EdgeLatch latch(std::size_t e, double t_k_s, double stale_after_s) noexcept {
    EdgeLatch l;
    if (!heard(e)) return l;
    l.age_s = t_k_s - sent_at_s_[e];
    const bool stale = !fresh(l.age_s, stale_after_s);
    if (stale != this->stale(e)) l.change = stale ? EdgeLatch::Change::became_stale : EdgeLatch::Change::recovered;
    stale_[e] = stale ? 1 : 0;
    l.in_sums = !stale;
    return l;
  }

  /// Edge `to` takes over what edge `from` of `other` holds (same columns): a graph change
  /// keeps the messages of the senders that stay.
  void carry(std::size_t to, const LatchTable& other, std::size_t from) noexcept;

  /// For the fleet engine's prefetch of the rows ahead.
  const RobotBroadcast* broadcast_data() const noexcept { return broadcast_.data(); }
  const std::int64_t* k_data() const noexcept { return k_.data(); }

  /// Bytes held by the columns.
  std::size_t memory_bytes() const noexcept;

 private:
  Columns columns_;
  std::vector<RobotBroadcast> broadcast_;
  std::vector<std::int64_t> k_;
  std::vector<double> sent_at_s_;     // message columns
  std::vector<Pose> pose_;            // message columns
  std::vector<std::uint8_t> stale_;   // message columns
};

}  // namespace cotrack
