#pragma once
// When a message on its way counts as arrived, and in which order messages that arrive
// together are handed over: the one arrival test and the one tie rule of the latch
// (latch_table.hpp), shared by the general simulator (sim/closed_loop.cpp), the fleet engine
// (sim/fleet_engine.cpp) and a network node's receive step (runtime/node_core.cpp).
//
// - Arrival: a message arriving at t_a is there by the instant t if t_a ≤ t + 1 ns
//   (`arrived_by`). The nanosecond makes a delay of exactly m·T0 mean m samples whatever the
//   rounding of t_k + d, in every engine alike.
// - Ties: messages that arrive at the same instant are handed over in the order they were
//   put on their way (`DeliveryQueue`), so a later message of one sender supersedes an
//   earlier one however the heap orders equal keys.

#include <cstdint>
#include <queue>
#include <utility>
#include <vector>

namespace cotrack {

/// A message that arrives within this time after an instant counts as arrived by it: a delay
/// of exactly m·T0 then means m samples, whatever the rounding of t_k + d.
inline constexpr double kArrivalTolerance_s = 1e-9;

/// Whether a message arriving at `arrival_s` is there by the instant `t_s`.
constexpr bool arrived_by(double arrival_s, double t_s) noexcept { return arrival_s <= t_s + kArrivalTolerance_s; }

/// Messages on their way, handed over by arrival time; equal arrival times in the order pushed.
template <class Payload>
class DeliveryQueue {
 public:
  void push(double arrival_s, Payload payload) { heap_.push({arrival_s, order_++, std::move(payload)}); }
  bool empty() const noexcept { return heap_.empty(); }
  std::size_t size() const noexcept { return heap_.size(); }
  /// The earliest arrival on its way (the queue must not be empty).
  double next_arrival_s() const noexcept { return heap_.top().arrival_s; }

  /// Hands `deliver` every payload that has arrived by `t_s` (arrived_by), earliest first.
  /// `deliver` may push onto the queue.
  template <class Deliver>
  void deliver_until(double t_s, Deliver&& deliver) {
    while (!heap_.empty() && arrived_by(heap_.top().arrival_s, t_s)) {
      Payload payload = heap_.top().payload;
      heap_.pop();
      deliver(payload);
    }
  }

 private:
  struct Entry {
    double arrival_s;
    std::uint64_t order;  // push order: the tie rule
    Payload payload;
    bool operator>(const Entry& o) const { return arrival_s != o.arrival_s ? arrival_s > o.arrival_s : order > o.order; }
  };
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap_;
  std::uint64_t order_ = 0;
};

}  // namespace cotrack
