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
  std::vector<Mailbox> boxes;
  boxes.reserve(in_neighbours.size());
  for (const InNeighbour& nb : in_neighbours) {
    if (nb.j == id_ || nb.j < 0 || !(nb.weight > 0))
      throw std::invalid_argument("RobotController: bad in-neighbour");
    if (!boxes.empty() && nb.j <= boxes.back().edge.j)
      throw std::invalid_argument("RobotController: in-neighbours must be sorted by id");
    Mailbox box{nb, std::nullopt, false};
    if (const Mailbox* old = mailbox_of(nb.j)) box.newest = old->newest, box.stale = old->stale;
    boxes.push_back(std::move(box));
  }
  boxes_ = std::move(boxes);
  neighbours_.assign(in_neighbours.begin(), in_neighbours.end());
  inbox_.reserve(boxes_.size());
}

RobotController::Mailbox* RobotController::mailbox_of(int j) noexcept {
  // In-neighbour lists are short and sorted: a binary search beats a map.
  auto it = std::lower_bound(boxes_.begin(), boxes_.end(), j,
                             [](const Mailbox& b, int id) { return b.edge.j < id; });
  return it != boxes_.end() && it->edge.j == j ? &*it : nullptr;
}

const BroadcastMessage* RobotController::held_from(int j) const noexcept {
  Mailbox* box = const_cast<RobotController*>(this)->mailbox_of(j);
  return box && box->newest ? &*box->newest : nullptr;
}

Receipt RobotController::receive(const BroadcastMessage& m) {
  Mailbox* box = mailbox_of(m.sender);
  Receipt r = Receipt::accepted;
  if (!box) r = Receipt::not_in_neighbour;
  else if (!finite(m)) r = Receipt::non_finite;
  else if (record_.k >= 0 && options_.max_index_gap != INT64_MAX &&
           (m.k > record_.k + options_.max_index_gap || m.k < record_.k - options_.max_index_gap))
    r = Receipt::index_out_of_range;
  if (r != Receipt::accepted) {
    ++counters_.ignored;
    return r;
  }
  if (box->newest && m.k < box->newest->k) return Receipt::superseded;  // reordered: keep the newer
  box->newest = m;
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
  for (Mailbox& box : boxes_) {
    if (!box.newest) {
      ++record_.left_out;
      continue;
    }
    const BroadcastMessage& m = *box.newest;
    const double age = t_k - m.sent_at_s;
    const bool stale = age > options_.stale_after_s;
    if (stale != box.stale) (stale ? record_.became_stale : record_.recovered).push_back(box.edge.j);
    box.stale = stale;
    if (stale) {
      ++record_.left_out;
      continue;
    }
    // A message from the same instant needs no prediction (and keeps the ideal loop's bits).
    const RobotBroadcast b = options_.compensate && m.sent_at_s != t_k
                                 ? broadcast_of(options_.compensate(m.pose, m.sent_at_s, t_k))
                                 : m.broadcast;
    inbox_.push_back({box.edge.weight, b});
    ++record_.heard;
    record_.sum_age_s += age;
    record_.max_age_s = std::max(record_.max_age_s, age);
  }
  if (hold_.tracks_reference()) {
    // (K1) against the leader's latched pose (its only in-neighbour), then (K4)'s feedback.
    errors_ = {};
    for (const Mailbox& box : boxes_) {
      if (box.edge.j != 0 || !box.newest || box.stale) continue;
      const BroadcastMessage& m = *box.newest;
      const Pose leader = options_.compensate && m.sent_at_s != t_k ? options_.compensate(m.pose, m.sent_at_s, t_k)
                                                                   : m.pose;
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
