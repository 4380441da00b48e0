#include "cotrack/control/robot_controller.hpp"

#include <algorithm>
#include <stdexcept>

namespace cotrack {

namespace {

bool finite(const BroadcastMessage& m) noexcept {
  return std::isfinite(m.sent_at_s) && std::isfinite(m.pose.x) && std::isfinite(m.pose.y) &&
         std::isfinite(m.pose.theta) && std::isfinite(m.broadcast.theta) && std::isfinite(m.broadcast.x_tilde);
}

}  // namespace

RobotController::RobotController(int id, std::span<const InNeighbour> in_neighbours,
                                 RobotControllerOptions options)
    : id_(id), hold_(options.law), options_(std::move(options)) {
  if (id < 1) throw std::invalid_argument("RobotController: robot ids start at 1");
  if (!(options_.gains.kv > 0) || !(options_.gains.komega > 0))
    throw std::invalid_argument("RobotController: gains must be positive");
  if (hold_.tracks_reference() &&
      !(options_.tracking.kx > 0 && options_.tracking.ky > 0 && options_.tracking.ktheta > 0))
    throw std::invalid_argument("RobotController: Kanayama's gains must be positive");
  if (!options_.trigger.periodic()) {
    const TriggerSpec& t = options_.trigger;
    if (!(t.c0 >= 0) || !(t.c1 >= 0) || !(t.alpha >= 0) || !std::isfinite(t.c0) || !std::isfinite(t.c1))
      throw std::invalid_argument("RobotController: trigger c0, c1, alpha must be finite and >= 0");
    if (t.predictor == TriggerPredictor::leader && !options_.compensate)
      throw std::invalid_argument("RobotController: the leader predictor needs the motion predictor (compensate)");
    // An invariant, not the user's message: the scenario reader refuses the hold predictor with
    // network.compensation: leader and says why, naming the key (io/scenario_sections.cpp).
    if (t.predictor == TriggerPredictor::hold && options_.compensate)
      throw std::invalid_argument("RobotController: the hold predictor with compensating receivers");
  }
  set_in_neighbours(in_neighbours);
}

void RobotController::set_in_neighbours(std::span<const InNeighbour> in_neighbours) {
  // Kanayama's law (K2) needs the leader's pose and nothing else: a leader-to-all network.
  // Any other list would silently leave robots without their reference.
  if (hold_.tracks_reference() && (in_neighbours.size() != 1 || in_neighbours[0].j != 0))
    throw std::invalid_argument("RobotController: Kanayama's law hears the leader (node 0) and only the leader");
  for (std::size_t e = 0; e < in_neighbours.size(); ++e) {
    const InNeighbour& nb = in_neighbours[e];
    if (nb.j == id_ || nb.j < 0 || !(nb.weight > 0))
      throw std::invalid_argument("RobotController: bad in-neighbour");
    if (e > 0 && nb.j <= in_neighbours[e - 1].j)
      throw std::invalid_argument("RobotController: in-neighbours must be sorted by id");
  }
  LatchTable mailbox(in_neighbours.size(), LatchTable::Columns::message);
  for (std::size_t e = 0; e < in_neighbours.size(); ++e)
    if (const std::size_t old = edge_of(in_neighbours[e].j); old != kNoEdge) mailbox.carry(e, mailbox_, old);
  mailbox_ = std::move(mailbox);
  neighbours_.assign(in_neighbours.begin(), in_neighbours.end());
  inbox_.reserve(neighbours_.size());
}

std::size_t RobotController::edge_of(int j) const noexcept {
  // In-neighbour lists are short and sorted: a binary search beats a map.
  auto it = std::lower_bound(neighbours_.begin(), neighbours_.end(), j,
                             [](const InNeighbour& nb, int id) { return nb.j < id; });
  return it != neighbours_.end() && it->j == j ? static_cast<std::size_t>(it - neighbours_.begin()) : kNoEdge;
}

std::optional<BroadcastMessage> RobotController::held_from(int j) const noexcept {
  const std::size_t e = edge_of(j);
  if (e == kNoEdge || !mailbox_.heard(e)) return std::nullopt;
  return BroadcastMessage{j, mailbox_.k(e), mailbox_.sent_at_s(e), mailbox_.pose(e), mailbox_.broadcast(e)};
}

Receipt RobotController::receive(const BroadcastMessage& m) {
  const std::size_t e = edge_of(m.sender);
  Receipt r = Receipt::accepted;
  if (e == kNoEdge) r = Receipt::not_in_neighbour;
  else if (!finite(m)) r = Receipt::non_finite;
  else if (record_.k >= 0 && options_.max_index_gap != INT64_MAX &&
           (m.k > record_.k + options_.max_index_gap || m.k < record_.k - options_.max_index_gap))
    r = Receipt::index_out_of_range;
  if (r != Receipt::accepted) {
    ++counters_.ignored;
    return r;
  }
  // Reordered: the newer one held stays (the latch table's rule).
  if (!mailbox_.receive(e, m.k, m.sent_at_s, m.pose, m.broadcast)) return Receipt::superseded;
  ++counters_.received;
  return Receipt::accepted;
}

const BroadcastMessage& RobotController::broadcast_at(std::int64_t k, double t_k_s, const Pose& measured_shifted) {
  own_ = message_of(id_, k, t_k_s, measured_shifted);
  return own_;
}

bool RobotController::decide_broadcast() {
  bool send = true;
  if (!options_.trigger.periodic() && last_sent_) {
    const BroadcastMessage& m = *last_sent_;
    // What the receivers latch from m at this instant: (T2), or (T3) as RobotController::latch
    // computes it for a message from an earlier instant.
    const RobotBroadcast predicted = options_.compensate && m.sent_at_s != own_.sent_at_s
                                         ? broadcast_of(options_.compensate(m.pose, m.sent_at_s, own_.sent_at_s))
                                         : m.broadcast;
    send = triggers(options_.trigger, own_.broadcast, predicted, own_.sent_at_s);  // (T1)
  }
  if (send) {
    last_sent_ = own_;
    ++counters_.broadcasts;
  } else {
    ++counters_.suppressed;
  }
  return send;
}

const LatchRecord& RobotController::latch(const LeaderBroadcast& leader_at_sample) {
  const double t_k = own_.sent_at_s;
  record_.k = own_.k;
  record_.t_s = t_k;
  record_.heard = record_.left_out = 0;
  record_.max_age_s = record_.sum_age_s = 0.0;
  record_.became_stale.clear();
  record_.recovered.clear();
  inbox_.clear();
  for (std::size_t e = 0; e < neighbours_.size(); ++e) {
    const EdgeLatch l = mailbox_.latch(e, t_k, options_.stale_after_s);
    if (l.change != EdgeLatch::Change::none)
      (l.change == EdgeLatch::Change::became_stale ? record_.became_stale : record_.recovered)
          .push_back(neighbours_[e].j);
    if (!l.in_sums) {
      ++record_.left_out;
      continue;
    }
    // A message from the same instant needs no prediction (and keeps the ideal loop's bits).
    const double sent_at = mailbox_.sent_at_s(e);
    const RobotBroadcast b = options_.compensate && sent_at != t_k
                                 ? broadcast_of(options_.compensate(mailbox_.pose(e), sent_at, t_k))
                                 : mailbox_.broadcast(e);
    inbox_.push_back({neighbours_[e].weight, b});
    ++record_.heard;
    record_.sum_age_s += l.age_s;
    record_.max_age_s = std::max(record_.max_age_s, l.age_s);
  }
  if (hold_.tracks_reference()) {
    // (K1) against the leader's latched pose (its only in-neighbour), then (K4)'s feedback.
    errors_ = {};
    for (std::size_t e = 0; e < neighbours_.size(); ++e) {
      if (neighbours_[e].j != 0 || !mailbox_.heard(e) || mailbox_.stale(e)) continue;
      const double sent_at = mailbox_.sent_at_s(e);
      const Pose leader = options_.compensate && sent_at != t_k ? options_.compensate(mailbox_.pose(e), sent_at, t_k)
                                                                : mailbox_.pose(e);
      errors_ = cotrack::tracking_errors(leader, own_.pose);
    }
    tracking_ = kanayama_feedback(errors_, options_.tracking);
  } else {
    // (cont-000): the feedback of the robot's LocalView at t_k.
    feedback_ = consensus_feedback({own_.broadcast, inbox_, leader_at_sample, options_.gains});
  }
  held_ = leader_at_sample;
  ++counters_.samples;
  counters_.latched_messages += static_cast<std::uint64_t>(record_.heard);
  counters_.sum_age_s += record_.sum_age_s;
  counters_.max_age_s = std::max(counters_.max_age_s, record_.max_age_s);
  return record_;
}

}  // namespace cotrack
