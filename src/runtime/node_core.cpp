#include "cotrack/runtime/node_core.hpp"

#include "cotrack/model/arc.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace cotrack {

const char* event_name(NodeEvent::Kind kind) {
  switch (kind) {
    case NodeEvent::Kind::stale: return "stale";
    case NodeEvent::Kind::recovered: return "recovered";
    case NodeEvent::Kind::lost_path: return "lost-path";
    case NodeEvent::Kind::regained_path: return "regained-path";
    case NodeEvent::Kind::odom_timeout: return "odom-timeout";
    case NodeEvent::Kind::odom_back: return "odom-back";
    case NodeEvent::Kind::skipped_samples: return "skipped-samples";
  }
  return "?";
}

namespace {

/// Two stamps this close are the same instant (odometry "stamped t_k").
constexpr double kSameInstantS = 1e-6;

RobotControllerOptions controller_options(const Scenario& s, const NodeOptions& o) {
  // Invariants, not the user's messages: `cotrack node` and `cotrack launch` refuse these laws
  // and triggers first and say why, naming the file and key (refuse_off_network_laws).
  if (s.controller.law == Law::continuous || is_kanayama(s.controller.law))
    throw std::invalid_argument("NodeCore: a law other than sampled or naive-hold");
  if (!s.controller.trigger.periodic())
    throw std::invalid_argument("NodeCore: an event trigger");
  RobotControllerOptions c;
  c.law = s.controller.law;
  c.gains = s.controller.gains;
  c.stale_after_s = s.runtime.stale_after(s.controller.period_s);
  c.max_index_gap = o.max_index_gap;
  return c;
}

const RobotSpec& robot_spec(const Scenario& s, int robot) {
  if (robot < 1 || robot > s.num_robots())
    throw std::invalid_argument("robot " + std::to_string(robot) + " is not in the scenario (ids 1.." +
                                std::to_string(s.num_robots()) + ")");
  return s.robots[static_cast<std::size_t>(robot - 1)];
}

}  // namespace

NodeCore::NodeCore(const Scenario& s, int robot, NodeOptions options)
    : leader_(s.leader), robot_(robot), offset_(robot_spec(s, robot).offset), period_(s.controller.period_s),
      gather_(s.runtime.gather(s.controller.period_s)), odom_timeout_(s.runtime.odom_timeout(s.controller.period_s)),
      command_period_(1.0 / options.command_rate_hz), drive_(robot_spec(s, robot).drive), stale_after_(s.runtime.stale_after(s.controller.period_s)), options_(std::move(options)),
      controller_(robot, s.graph.in_neighbours(robot), controller_options(s, options_)),
      plausibility_(runtime::PlausibilityLimits::of(s)),
      channel_(options_.receive_channel, options_.seed) {
  if (!(options_.command_rate_hz > 0) || !std::isfinite(options_.command_rate_hz))
    throw std::invalid_argument("the command rate must be positive");
  for (const InNeighbour& nb : controller_.in_neighbours()) {
    seen_k_.emplace_back(nb.j, INT64_MIN);
    stats_.missed_by_neighbour.emplace_back(nb.j, 0);
  }
}

/// Finite and within the bounds of a robot's pose.
bool plausible(const Pose& p) noexcept {
  return std::abs(p.x) <= kAbsurdPosition_m && std::abs(p.y) <= kAbsurdPosition_m && std::abs(p.theta) <= kAbsurdHeading_rad;
}

void NodeCore::on_odometry(double stamp_s, const Pose& world, double now_s) {
  if (!std::isfinite(stamp_s) || !plausible(world)) {
    ++stats_.ignored;
    return;
  }
  if (!odometry_.empty() && stamp_s < odometry_.back().stamp_s) return;  // out of order: keep the newer
  if (!odometry_.empty() && stamp_s == odometry_.back().stamp_s) {  // repeated: the base is still there
    last_odom_arrival_s_ = now_s;
    return;
  }
  // Received no earlier than stamped: under sim time the plant publishes the odometry of t just
  // before the clock message of t, so a node may take it while its clock still reads the previous
  // instant (and on the system clock, a stamp ahead of the receiver is clock offset).
  const double arrived_s = std::max(now_s, stamp_s);
  odometry_.push_back({stamp_s, world, arrived_s});
  while (odometry_.size() > 256) odometry_.pop_front();
  last_odom_arrival_s_ = arrived_s;
}

void NodeCore::on_broadcast(const BroadcastMessage& m, double now_s, double written_s) {
  // Not an in-edge (there is no channel to draw for), or numbers no robot has.
  if (!controller_.hears(m.sender) || !plausible(m.pose) || !std::isfinite(m.sent_at_s)) {
    ++stats_.ignored;
    return;
  }
  // Not a pose its sender could have sent now (runtime/plausibility.hpp): now on the fleet's
  // clock, which under lockstep may be ahead of the last clock message this node has taken.
  switch (plausibility_.check(m.sender, m.k, m.pose, std::max(now_s, clock_may_reach_s_))) {
    case runtime::Plausibility::ahead: ++stats_.refused_ahead; return;
    case runtime::Plausibility::jump: ++stats_.refused_jump; return;
    case runtime::Plausibility::ok: break;
  }
  for (auto& [j, k] : seen_k_)
    if (j == m.sender) k = std::max(k, m.k);
  // Of the sample latched last: it came after the gather gave up on it.
  if (latched_once_ && next_k_ && m.k == *next_k_ - 1) {
    ++stats_.late_arrivals;
    if (std::isfinite(written_s)) stats_.late_written_s.push_back(written_s - sample_time(m.k));
  }
  // The receive step of the channel: the same seeded draws as the simulator's, on the same
  // key (sender, receiver, k), so a network run loses exactly the simulator's messages.
  if (options_.receive_channel.has_loss() || options_.receive_channel.has_delay()) {
    const Transmission t = channel_.transmit(m.sender, robot_, m.k, m.sent_at_s);
    if (!t.delivered) {
      ++stats_.dropped;
      return;
    }
    if (!arrived_by(t.arrival_s, now_s)) {
      pending_.push(t.arrival_s, m);
      return;
    }
  }
  deliver(m);
}

void NodeCore::deliver(const BroadcastMessage& m) {
  // Of a sample this node has not reached yet (the leader's go out ahead of their instants,
  // runtime/leader_process.hpp; a neighbour may run ahead of a stalled node): held until it
  // has, so that no latch uses a pose from after its own t_k, as none does in the simulator.
  // Beyond max_index_gap the controller refuses it (counted as ignored).
  if (next_k_ && m.k > *next_k_ && m.k - *next_k_ <= options_.max_index_gap) {
    ahead_.push_back(m);
    return;
  }
  const Receipt r = controller_.receive(m);
  if (r == Receipt::accepted) ++stats_.received;
  else if (r != Receipt::superseded) ++stats_.ignored;
}

bool NodeCore::expected(std::size_t e) const {
  // The latch leaves a neighbour out once its message is older than stale_after; one never
  // heard is measured from the node's first sample.
  const LatchTable& held = controller_.mailbox();
  return fresh(sample_time(*next_k_) - (held.heard(e) ? held.sent_at_s(e) : first_sample_s_), stale_after_);
}

bool NodeCore::missing_from(std::size_t e) const {
  const LatchTable& held = controller_.mailbox();
  return !(held.heard(e) && held.k(e) >= *next_k_);
}

int NodeCore::missing_of_current_sample(bool expected_only) const {
  int missing = 0;
  for (std::size_t e = 0; e < controller_.in_neighbours().size(); ++e) {
    if (!missing_from(e)) continue;
    if (expected_only && !expected(e)) continue;
    ++missing;
  }
  return missing;
}

int NodeCore::awaiting_from_network() const {
  if (!gathering_) return 0;
  int awaiting = 0;
  for (std::size_t e = 0; e < seen_k_.size(); ++e)  // seen_k_ is in the controller's in-edge order
    if (seen_k_[e].second < *next_k_ && expected(e)) ++awaiting;
  return awaiting;
}

Pose NodeCore::own_pose_at(double t_k) {
  // The odometry stamped t_k, or else the newest one not after t_k (or the oldest there is)
  // advanced along the last command.
  const Odometry* best = nullptr;
  for (auto it = odometry_.rbegin(); it != odometry_.rend(); ++it) {
    if (std::abs(it->stamp_s - t_k) <= kSameInstantS) {
      used_odom_arrival_s_ = it->arrived_s;
      return it->world;
    }
    if (it->stamp_s <= t_k) {
      best = &*it;
      break;
    }
  }
  if (!best) best = &odometry_.front();
  used_odom_arrival_s_ = best->arrived_s;
  ++stats_.own_pose_advanced;
  return advance_along_arc(best->world, last_command_, t_k - best->stamp_s);
}

void NodeCore::latch(double now_s) {
  const double t_k = sample_time(*next_k_);
  const int missing = missing_of_current_sample();
  for (std::size_t e = 0; e < stats_.missed_by_neighbour.size(); ++e)  // in the controller's in-edge order
    stats_.missed_by_neighbour[e].second += missing_from(e) ? 1 : 0;
  const LatchRecord& rec = controller_.latch(leader_at(t_k));
  ++stats_.samples;
  stats_.missed += static_cast<std::uint64_t>(missing);
  if (missing == 0) ++stats_.gathered_all;
  stats_.latch_lag_s.push_back(now_s - t_k);
  if (!latched_once_)
    stats_.first_latch_wait_s =
        now_s - t_k - (jitter_seen_k_ == *next_k_ && !stats_.sample_jitter_s.empty() ? stats_.sample_jitter_s.back() : 0.0);
  for (int j : rec.became_stale) events_.push_back({NodeEvent::Kind::stale, t_k, j, 0});
  for (int j : rec.recovered) events_.push_back({NodeEvent::Kind::recovered, t_k, j, 0});
  const bool lost = rec.heard == 0 && !controller_.in_neighbours().empty();
  if (lost != lost_path_) events_.push_back({lost ? NodeEvent::Kind::lost_path : NodeEvent::Kind::regained_path, t_k, 0, 0});
  lost_path_ = lost;
  latched_once_ = true;
  gathering_ = false;
  ++*next_k_;
}

NodeStep NodeCore::poll(double now_s) {
  NodeStep step;
  last_poll_s_ = now_s;
  pending_.deliver_until(now_s, [this](const BroadcastMessage& m) { deliver(m); });
  // A node joins at the fleet's next sample (a restarted one too): no past sample is replayed.
  // Nothing is sampled before t = 0, the leader's origin.
  if (!next_k_) next_k_ = std::max<std::int64_t>(0, static_cast<std::int64_t>(std::ceil(now_s / period_ - 1e-9)));
  release_reached_samples();
  // The fleet's start: at rest until its first command, the robot's pose at t_0 is its pose
  // now, so sample 0's broadcast can go out ahead (stamped t_0: what a receiver, its channel
  // and its staleness see is a broadcast of t_0).
  if (sample_0_ahead_due(now_s)) {
    step.broadcast = controller_.broadcast_at(0, 0.0, shift_by_offset(own_pose_at(0.0), offset_));
    sent_sample_0_ahead_ = stats_.sample_0_sent_ahead = true;
  }
  // The jitter of the sampling instant: when the node first sees its clock past t_k (before
  // any wait for its own odometry of t_k).
  if (!gathering_ && now_s >= sample_time(*next_k_) && jitter_seen_k_ != *next_k_) {
    jitter_seen_k_ = *next_k_;
    stats_.sample_jitter_s.push_back(now_s - sample_time(*next_k_));
  }
  if (!gathering_ && now_s >= sample_time(*next_k_) && !awaiting_odometry(now_s)) {
    // Fallen behind by more than a period (a stalled process): take the current sample.
    const auto current = static_cast<std::int64_t>(std::floor(now_s / period_ + 1e-9));
    if (current > *next_k_) {
      events_.push_back({NodeEvent::Kind::skipped_samples, now_s, 0, current - *next_k_});
      next_k_ = current;
      release_reached_samples();  // the messages of the sample it now takes, held until now
    }
    const double t_k = sample_time(*next_k_);
    first_sample_s_ = std::min(first_sample_s_, t_k);
    // Sent ahead at the start (above): the message latched is the one its neighbours hold.
    if (!(sent_sample_0_ahead_ && *next_k_ == 0))
      step.broadcast = controller_.broadcast_at(*next_k_, t_k, shift_by_offset(own_pose_at(t_k), offset_));
    gathering_ = true;
    gather_until_ = t_k + gather_;
    gather_extended_ = false;
  }
  if (gathering_) {
    const bool all_in = missing_of_current_sample(/*expected_only=*/true) == 0;
    // Woken late to the gather's deadline: the network is given back the time the node (and
    // the machine with it) did not run, once.
    const double late_s = now_s - gather_until_;
    if (!all_in && options_.late_wake_s > 0 && !gather_extended_ && late_s > options_.late_wake_s) {
      gather_until_ = now_s + std::min(late_s, gather_);
      gather_extended_ = true;
      ++stats_.gathers_extended;
    }
    if (all_in || now_s >= gather_until_) {
      latch(now_s);
      step.latched = true;
    }
  }
  if ((now_s >= next_command_s_ && !gathering_) || step.latched) {
    // The command takes effect when the node latches, and then at the command rate.
    next_command_s_ = (std::floor(now_s / command_period_ + 1e-9) + 1) * command_period_;
    const bool silent = now_s - last_odom_arrival_s_ > odom_timeout_;
    if (silent && latched_once_) {
      if (!stopped_) events_.push_back({NodeEvent::Kind::odom_timeout, now_s, 0, 0});
      stopped_ = true;
      ++stats_.safe_stops;
      step.command = Velocity{0.0, 0.0};
    } else if (latched_once_) {
      if (stopped_) events_.push_back({NodeEvent::Kind::odom_back, now_s, 0, 0});
      stopped_ = false;
      step.command = controller_.command(leader_at(now_s));  // (cont-000): v0, ω0 afresh
    }
    if (step.command) {
      // What its base does with it: through the drive's wheel limits, if it has one.
      last_command_ = drive_ ? apply_drive(*drive_, *step.command).applied : *step.command;
      ++stats_.commands;
      if (step.latched) stats_.odom_to_command_s.push_back(now_s - used_odom_arrival_s_);
    }
  }
  return step;
}

void NodeCore::clock_may_reach(double t_s) noexcept {
  if (std::isfinite(t_s)) clock_may_reach_s_ = std::max(clock_may_reach_s_, t_s);
}

bool NodeCore::awaiting_odometry(double now_s) const noexcept {
  if (!next_k_ || gathering_) return false;
  const double t_k = sample_time(*next_k_);
  if (now_s < t_k) return false;
  if (odometry_.empty()) return true;
  return odometry_.back().stamp_s < t_k - kSameInstantS && now_s < t_k + options_.odom_wait_s;
}

void NodeCore::release_reached_samples() {
  if (ahead_.empty()) return;
  std::stable_sort(ahead_.begin(), ahead_.end(), [](const BroadcastMessage& a, const BroadcastMessage& b) { return a.k < b.k; });
  std::size_t n = 0;
  while (n < ahead_.size() && ahead_[n].k <= *next_k_) ++n;
  std::vector<BroadcastMessage> reached(ahead_.begin(), ahead_.begin() + static_cast<std::ptrdiff_t>(n));
  ahead_.erase(ahead_.begin(), ahead_.begin() + static_cast<std::ptrdiff_t>(n));
  for (const BroadcastMessage& m : reached) deliver(m);
}

bool NodeCore::sample_0_ahead_pending() const noexcept {
  return options_.start_lead_s > 0 && !sent_sample_0_ahead_ && next_k_ && *next_k_ == 0 && !latched_once_ &&
         !gathering_ && stats_.commands == 0;
}

bool NodeCore::sample_0_ahead_due(double now_s) const noexcept {
  return sample_0_ahead_pending() && now_s < 0.0 && now_s >= -options_.start_lead_s && !odometry_.empty();
}

double NodeCore::next_wakeup_s() const noexcept {
  double t = gathering_ ? HUGE_VAL : next_command_s_;
  if (sample_0_ahead_pending() && last_poll_s_ < -options_.start_lead_s) t = std::min(t, -options_.start_lead_s);
  if (next_k_) {
    const double t_k = sample_time(*next_k_);
    // At t_k itself, waiting for its odometry: until the wait's end at the latest.
    const double sample = awaiting_odometry(last_poll_s_) ? t_k + options_.odom_wait_s : t_k;
    t = std::min(t, gathering_ ? gather_until_ : sample);
  }
  if (!pending_.empty()) t = std::min(t, pending_.next_arrival_s());
  return t;
}

}  // namespace cotrack
