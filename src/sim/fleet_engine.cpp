#include "cotrack/sim/fleet_engine.hpp"

#include "cotrack/error.hpp"
#include "cotrack/sim/divergence.hpp"
#include "cotrack/sim/sincos_batch.hpp"

#include <algorithm>
#include <atomic>
#include <barrier>
#include <bit>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>

namespace cotrack {

std::optional<EngineRefusal> fleet_engine_refusal(const Imperfections& imp) {
  if (imp.network.compensation != Compensation::none)
    return EngineRefusal{"network.compensation",
                         "the fleet engine does not advance latched messages along the leader's motion; "
                         "`cotrack run` (the general simulator) does"};
  if (!imp.clocks.ideal())
    return EngineRefusal{"clocks",
                         "the fleet engine samples every robot at t_k = k*T0 (one shared grid); asynchronous "
                         "clocks need `cotrack run` (the general simulator)"};
  if (!imp.schedule.is_static())
    return EngineRefusal{"graph.schedule",
                         "the fleet engine runs one static graph; a time-varying graph needs `cotrack run` "
                         "(the general simulator)"};
  return std::nullopt;
}

std::optional<EngineRefusal> fleet_engine_refusal(const Scenario& s) {
  if (is_kanayama(s.controller.law))
    return EngineRefusal{"controller.law",
                         "the fleet engine runs the paper's laws (cont-000) and the naive hold only; Kanayama's "
                         "law needs `cotrack run` (the general simulator)"};
  if (!s.controller.trigger.periodic())
    return EngineRefusal{"controller.trigger",
                         "the fleet engine broadcasts every robot at every t_k; event-triggered broadcasting needs "
                         "`cotrack run` (the general simulator)"};
  for (const RobotSpec& r : s.robots)
    if (r.drive)
      return EngineRefusal{"drive",
                           "robot " + std::to_string(r.id) +
                               " has a differential-drive base whose wheels saturate; the fleet engine applies "
                               "the law's command as it is, so it would not saturate: `cotrack run` (the general "
                               "simulator) does"};
  return fleet_engine_refusal(s.imperfections);
}

FleetEngine::FleetEngine(std::shared_ptr<const LeaderTrack> track, Law law, Gains gains, InAdjacency graph,
                         std::vector<Pose> initial_shifted, std::vector<Offset> offsets,
                         FleetEngineOptions options)
    : FleetEngine((track ? void() : throw std::invalid_argument("FleetEngine: no leader track"), track),
                  std::nullopt, law, gains, std::move(graph), std::move(initial_shifted), std::move(offsets),
                  options) {}

FleetEngine::FleetEngine(const LeaderReference& leader, double period_s, double t_final_s, Law law, Gains gains,
                         InAdjacency graph, std::vector<Pose> initial_shifted, std::vector<Offset> offsets,
                         FleetEngineOptions options)
    : FleetEngine(nullptr, LeaderStepper(leader, period_s, t_final_s, options.quadrature_nodes), law, gains,
                  std::move(graph), std::move(initial_shifted), std::move(offsets), options) {}

FleetEngine::FleetEngine(std::shared_ptr<const LeaderTrack> track, std::optional<LeaderStepper> stepper, Law law,
                         Gains gains, InAdjacency graph, std::vector<Pose> initial_shifted,
                         std::vector<Offset> offsets, FleetEngineOptions options)
    : track_(std::move(track)), stepper_(std::move(stepper)), hold_(law), gains_(gains), graph_(std::move(graph)),
      options_(std::move(options)), n_(graph_.num_robots) {
  if (is_kanayama(law))
    throw InputError({"", 0, "controller.law"},
                     "the fleet engine runs the paper's laws only; Kanayama's law needs `cotrack run`");
  if (hold_.continuous())
    throw std::invalid_argument("FleetEngine: the continuous law is integrated by simulate()");
  if (const auto refusal = fleet_engine_refusal(options_.imperfections))
    throw InputError({"", 0, refusal->key}, refusal->reason);
  if (initial_shifted.size() != static_cast<std::size_t>(n_))
    throw std::invalid_argument("FleetEngine: one initial pose per robot");
  if (!offsets.empty() && offsets.size() != static_cast<std::size_t>(n_))
    throw std::invalid_argument("FleetEngine: one offset per robot (or none)");
  if (options_.threads < 1) throw std::invalid_argument("FleetEngine: threads must be >= 1");
  if (graph_.row_start.size() != static_cast<std::size_t>(n_) + 1 || graph_.row_start[0] != 0 ||
      graph_.row_start.back() != graph_.source.size() || graph_.weight.size() != graph_.source.size() ||
      !std::is_sorted(graph_.row_start.begin(), graph_.row_start.end()) ||
      std::any_of(graph_.source.begin(), graph_.source.end(), [&](std::int32_t j) { return j < 0 || j > n_; }))
    throw std::invalid_argument("FleetEngine: malformed CSR graph");
  for (int i = 1; i <= n_; ++i)
    max_in_degree_ = std::max<std::size_t>(max_in_degree_, graph_.row_start[i] - graph_.row_start[i - 1]);
  if (track_) {
    num_intervals_ = track_->num_intervals();
    period_ = track_->period(), t_final_ = track_->t_final();
    options_.quadrature_nodes = track_->nodes();
  } else {
    num_intervals_ = stepper_->num_intervals();
    period_ = stepper_->period(), t_final_ = stepper_->t_final();
    stream_.resize(2 * kLeaderChunk);
    stream_[0] = stepper_->first();  // and the rest of the first chunk
    stepper_->advance(stream_[0], stream_.data() + 1, std::min(kLeaderChunk - 1, num_intervals_));
  }
  const auto size = static_cast<std::size_t>(n_) + 1;
  pose_.resize(size);
  heading_.resize(size);
  sent_.resize(size);
  fb_.resize(size);
  const LeaderInterval& l0 = leader_at(0);
  pose_[0] = l0.pose;
  sent_[0] = l0.sent;

  // The imperfections: keys of the draws, per-edge state and the rings a delay needs.
  const Imperfections& imp = options_.imperfections;
  const std::uint64_t seed = options_.seed;
  noise_ = imp.noise;
  if (noise_.any()) {
    noise_key_.resize(size);
    for (int i = 1; i <= n_; ++i) noise_key_[static_cast<std::size_t>(i)] = noise_key(seed, i);
  }
  const NetworkSpec& net = imp.network;
  if (net.has_delay() || net.has_loss()) {
    channel_.emplace(net, seed);
    // Message m arrives by t_m + max delay ≤ t_{m+L} (to the arrival tolerance).
    if (net.has_delay()) lag_ = static_cast<int>(std::ceil(net.delay_s.hi / period_));
    const std::size_t edges = graph_.num_edges();
    latch_ = LatchTable(edges);
    loss_key_.resize(edges);
    const bool gilbert_elliott = net.loss_model == LossModel::gilbert_elliott;
    if (gilbert_elliott || !net.delay_s.constant() || !net.edge_loss.empty()) draws_.resize(edges);
    if (gilbert_elliott) links_.resize(edges);
    for (int i = 1; i <= n_; ++i)
      for (std::uint32_t e = graph_.row_start[i - 1]; e < graph_.row_start[i]; ++e) {
        const EdgeDraws d = channel_->edge_draws(graph_.source[e], i);
        loss_key_[e] = d.loss;
        if (!draws_.empty()) draws_[e] = d;
      }
    if (net.has_delay()) {
      const auto depth = static_cast<std::size_t>(lag_) + 1;
      arrival_.assign(edges * depth, HUGE_VAL);
      past_.resize(depth * size);
    }
    age_sum_.assign(size, 0.0);
  }
  {
    std::vector<double> theta(size), c(size), s(size);
    for (std::size_t i = 1; i < size; ++i) theta[i] = (pose_[i] = initial_shifted[i - 1]).theta;
    sincos_batch(theta.data() + 1, c.data() + 1, s.data() + 1, size - 1);  // as every later heading
    for (std::size_t i = 1; i < size; ++i) heading_[i] = {c[i], s[i]};
    if (noise_key_.empty()) {
      for (std::size_t i = 1; i < size; ++i) sent_[i] = broadcast_of(pose_[i], c[i], s[i]);
    } else {
      std::vector<Pose> measured(size);
      for (std::size_t i = 1; i < size; ++i) {
        measured[i] = measured_pose(noise_, noise_key_[i], 0, pose_[i]);
        theta[i] = measured[i].theta;
      }
      if (noise_.sigma_theta > 0) sincos_batch(theta.data() + 1, c.data() + 1, s.data() + 1, size - 1);
      for (std::size_t i = 1; i < size; ++i) sent_[i] = broadcast_of(measured[i], c[i], s[i]);
    }
  }
  if (!past_.empty()) std::copy(sent_.begin(), sent_.end(), past_.begin());  // slot 0
  initial_shifted = {};
  if (!offsets.empty()) {
    offsets_.reserve(offsets.size() + 1);
    offsets_.push_back({});
    offsets_.insert(offsets_.end(), offsets.begin(), offsets.end());
  }
}

FleetEngine FleetEngine::from_scenario(const Scenario& s, FleetEngineOptions options,
                                       std::shared_ptr<const LeaderTrack> track) {
  if (track && (track->period() != s.controller.period_s || track->t_final() != s.simulation.t_final_s ||
                track->nodes() != options.quadrature_nodes))
    throw std::invalid_argument("FleetEngine: the leader track does not match the scenario");
  std::vector<Pose> initial;
  std::vector<Offset> offsets;
  initial.reserve(s.robots.size());
  bool any_offset = false;
  for (const RobotSpec& r : s.robots) {
    initial.push_back(shift_by_offset(r.initial_pose, r.offset));
    offsets.push_back(r.offset);
    any_offset = any_offset || r.offset.px != 0 || r.offset.py != 0;
  }
  if (!any_offset) offsets.clear();
  if (const auto refusal = fleet_engine_refusal(s))
    throw InputError({s.source, 0, refusal->key}, refusal->reason);
  options.imperfections = s.imperfections;
  options.seed = s.seed;
  options.divergence_bound = s.simulation.divergence_bound;
  if (track)
    return FleetEngine(std::move(track), s.controller.law, s.controller.gains, InAdjacency::from_digraph(s.graph),
                       std::move(initial), std::move(offsets), options);
  return FleetEngine(s.leader, s.controller.period_s, s.simulation.t_final_s, s.controller.law, s.controller.gains,
                     InAdjacency::from_digraph(s.graph), std::move(initial), std::move(offsets), options);
}

Pose FleetEngine::world_pose(int i) const noexcept {
  const Pose& p = pose_[static_cast<std::size_t>(i)];
  return offsets_.empty() ? p : unshift_by_offset(p, offsets_[static_cast<std::size_t>(i)]);
}

Velocity FleetEngine::input(int i) const {
  const LeaderBroadcast& b = leader().broadcast;
  if (i == 0) return {b.v0, b.omega0};
  return hold_.command(latched(i), b, b);  // at the sample itself: now = t_k
}

NodeTraffic FleetEngine::traffic() const {
  NodeTraffic t;
  const auto latches = static_cast<std::uint64_t>(latched_k_ + 1);
  t.samples = latches * (static_cast<std::uint64_t>(n_) + 1);
  if (!channel_) {  // the ideal network: every message delivered at once and latched
    t.sent = t.delivered = t.latched = latches * graph_.num_edges();
    return t;
  }
  t.sent = counts_.sent, t.delivered = counts_.delivered, t.lost = counts_.lost, t.latched = counts_.latched;
  double sum = 0.0;
  for (std::size_t i = 1; i < age_sum_.size(); ++i) sum += age_sum_[i];  // robot order, as the simulator
  t.mean_age_s = t.latched ? sum / static_cast<double>(t.latched) : 0.0;
  t.max_age_s = counts_.max_age_s;
  return t;
}

std::size_t FleetEngine::memory_bytes() const noexcept {
  return pose_.capacity() * sizeof(Pose) + heading_.capacity() * sizeof(UnitComplex) +
         sent_.capacity() * sizeof(RobotBroadcast) + fb_.capacity() * sizeof(ConsensusFeedback) +
         offsets_.capacity() * sizeof(Offset) + graph_.row_start.capacity() * sizeof(std::uint32_t) +
         graph_.source.capacity() * sizeof(std::int32_t) + graph_.weight.capacity() * sizeof(double) +
         noise_key_.capacity() * sizeof(DrawKey) + latch_.memory_bytes() +
         loss_key_.capacity() * sizeof(DrawKey) +
         draws_.capacity() * sizeof(EdgeDraws) + links_.capacity() * sizeof(GilbertElliottLink) +
         arrival_.capacity() * sizeof(double) + past_.capacity() * sizeof(RobotBroadcast) +
         age_sum_.capacity() * sizeof(double);
}

void FleetEngine::latch_range(std::size_t k, int begin, int end, std::vector<ReceivedBroadcast>& scratch) {
  // Sampling instant t_k: every robot latches its consensus feedback from its LocalView —
  // its own broadcast and its in-neighbours' — by the core's per-robot law (cont-000).
  // `scratch` holds at least the largest in-degree (run_impl sizes it).
  const LeaderBroadcast& b = leader_at(k).broadcast;
  const std::uint32_t* rs = graph_.row_start.data();
  const std::int32_t* src = graph_.source.data();
  const double* w = graph_.weight.data();
  const RobotBroadcast* sent = sent_.data();
  ReceivedBroadcast* inbox = scratch.data();
  ConsensusFeedback* fb = fb_.data();
  for (int i = begin; i < end; ++i) {
    const std::uint32_t e0 = rs[i - 1], e1 = rs[i];
    for (std::uint32_t e = e0; e < e1; ++e) {
      // Whole-struct copies: the law's 16-byte loads then forward from 16-byte stores.
      inbox[e - e0].weight = w[e];
      inbox[e - e0].from = sent[src[e]];
    }
    fb[i] = consensus_feedback({sent[i], std::span<const ReceivedBroadcast>(inbox, e1 - e0), b, gains_});
  }
}

void FleetEngine::latch_range_network(std::size_t k, int begin, int end, std::vector<ReceivedBroadcast>& scratch,
                                      TrafficCounts& counts) {
  // Sampling instant t_k on an imperfect network, as the general simulator runs it: every
  // node's message k goes through the channel on each out-edge; robot i then latches, per
  // in-edge, the newest message that has arrived (or keeps the one it had), and its law
  // sums over the in-edges heard so far, in CSR order — RobotController::latch's sums.
  const LeaderBroadcast& b = leader_at(k).broadcast;
  const auto kk = static_cast<std::int64_t>(k);
  const double t_k = sample_time(kk);
  const std::uint32_t* rs = graph_.row_start.data();
  const std::int32_t* src = graph_.source.data();
  const double* w = graph_.weight.data();
  const RobotBroadcast* sent = sent_.data();
  ConsensusFeedback* fb = fb_.data();
  const Channel& channel = *channel_;
  // Two inboxes: robot i's is filled while the law runs on robot i − 1's, so the law's loads
  // do not wait for the stores that just filled it (store forwarding fails on them).
  ReceivedBroadcast* inboxes[2] = {scratch.data(), scratch.data() + max_in_degree_};
  std::size_t pending_heard = 0;
  auto law = [&](int i, const ReceivedBroadcast* inbox, std::size_t heard) {
    fb[i] = consensus_feedback({sent[i], std::span<const ReceivedBroadcast>(inbox, heard), b, gains_});
  };
  const bool delayed = !past_.empty();
  const std::int64_t depth = lag_ + 1;
  const std::size_t slot = static_cast<std::size_t>(kk % depth);
  const std::size_t nodes = static_cast<std::size_t>(n_) + 1;
  std::uint64_t delivered = 0, lost = 0, latched = 0;  // in registers, added to `counts` at the end
  double max_age = counts.max_age_s;
  // The channel's draws between the reads of the broadcasts keep too few of those (random)
  // reads in flight: the broadcasts of a robot a few rows ahead are fetched in advance.
  constexpr int kAhead = 4;
  // Bernoulli loss alone (no delay, no per-edge override): Channel::transmit reduces to one
  // uniform per message against p, inline here; the held message is chosen without a branch
  // (a 30 % loss is a branch the predictor misses a third of the time).
  const bool bernoulli_only = draws_.empty() && links_.empty() && !delayed &&
                              channel.spec().loss_model == LossModel::bernoulli;
  const std::uint64_t lost_below = bernoulli_lost_below(channel.spec().loss_probability);
  std::uint64_t lost_bernoulli = 0, sent_bernoulli = 0;
  // The delivered masks of the edges [w0, w1), drawn a chunk at a time (bernoulli_delivered);
  // the range's edges are met in order.
  constexpr std::uint32_t kMaskChunk = 256;
  alignas(64) std::uint64_t delivered_mask[kMaskChunk];
  const std::uint32_t e_last = rs[end - 1];
  std::uint32_t w0 = 0, w1 = rs[begin - 1];
  const DrawKey* loss_key = loss_key_.data();
  LatchTable& table = latch_;
  for (int i = begin; i < end; ++i) {
    if (i + kAhead < end) {
      for (std::uint32_t e = rs[i + kAhead - 1]; e < rs[i + kAhead]; ++e) __builtin_prefetch(&sent[src[e]]);
      // The held messages, a few rows ahead.
      __builtin_prefetch(table.broadcast_data() + rs[i + kAhead - 1], 1);
      __builtin_prefetch(table.k_data() + rs[i + kAhead - 1], 1);
    }
    const std::uint32_t e0 = rs[i - 1], e1 = rs[i];
    ReceivedBroadcast* inbox = inboxes[i & 1];
    std::size_t heard = 0;
    double age_sum = 0.0, age_max = 0.0;
    for (std::uint32_t e = e0; e < e1; ++e) {
      const auto j = static_cast<std::size_t>(src[e]);
      if (bernoulli_only) {
        // Channel::lost, Bernoulli, for a chunk of edges at once; then masks, not branches.
        if (e == w1) {
          w0 = e;
          w1 = std::min(e_last, e + kMaskChunk);
          bernoulli_delivered(loss_key + w0, kk, lost_below, delivered_mask, w1 - w0);
          // The next chunk's keys are read in one burst: fetched now, they arrive in time.
          for (std::uint32_t q = w1; q < std::min(e_last, w1 + kMaskChunk); q += 8) __builtin_prefetch(loss_key + q);
        }
        const std::uint64_t keep_new = delivered_mask[e - w0];
        lost_bernoulli += 1 - (keep_new & 1);
        table.receive_current(e, kk, sent[j], keep_new);
      } else {
        GilbertElliottLink stateless;  // Bernoulli loss: the chain is not used
        const Transmission tr = channel.transmit(draws_.empty() ? EdgeDraws{loss_key[e], {}, {}, nullptr} : draws_[e], kk,
                                                 t_k, links_.empty() ? stateless : links_[e]);
        ++(tr.delivered ? delivered : lost);
        if (!delayed) {
          // Arrived at once: message k, the newest there is.
          if (tr.delivered) table.receive_current(e, kk, sent[j], ~std::uint64_t{0});
        } else {
          // Every message m < k − L not lost has arrived by t_{k−1} and was considered then.
          double* arrival = &arrival_[e * static_cast<std::size_t>(depth)];
          arrival[slot] = tr.delivered ? tr.arrival_s : HUGE_VAL;
          table.receive_newest_arrived(
              e, kk, std::max<std::int64_t>(0, kk - lag_), t_k, [&](std::int64_t m) { return arrival[static_cast<std::size_t>(m % depth)]; },
              [&](std::int64_t m) -> const RobotBroadcast& { return past_[static_cast<std::size_t>(m % depth) * nodes + j]; });
        }
      }
      if (!table.heard(e)) continue;  // not heard yet: left out of the sums
      inbox[heard].weight = w[e];
      inbox[heard].from = table.broadcast(e);
      ++heard;
      const double age = t_k - sample_time(table.k(e));
      age_sum += age;
      age_max = std::max(age_max, age);
    }
    if (bernoulli_only) sent_bernoulli += e1 - e0;
    latched += heard;
    max_age = std::max(max_age, age_max);
    age_sum_[static_cast<std::size_t>(i)] += age_sum;
    if (i > begin) law(i - 1, inboxes[(i - 1) & 1], pending_heard);
    pending_heard = heard;
  }
  if (end > begin) law(end - 1, inboxes[(end - 1) & 1], pending_heard);
  lost += lost_bernoulli;
  delivered += sent_bernoulli - lost_bernoulli;
  counts.sent += delivered + lost;
  counts.delivered += delivered;
  counts.lost += lost;
  counts.latched += latched;
  counts.max_age_s = max_age;
}

namespace {

/// What every robot's quadrature (2) on interval k shares: the rule scaled by h, the leader's
/// E_j and v_0 at the nodes, its heading increment D and broadcast.
template <int N>
struct IntervalConstants {
  static constexpr int pairs = (N - 2) / 2;
  double h = 0, dtheta = 0;
  LeaderBroadcast at_sample;
  double wh[N] = {}, dh[pairs > 0 ? pairs : 1] = {}, v0[N] = {};
  UnitComplex turn[N];

  IntervalConstants(const LeaderInterval& lead, const QuadratureRule& rule)
      : h(lead.h), dtheta(lead.dtheta), at_sample(lead.broadcast) {
    for (int j = 0; j < N; ++j) {
      const auto u = static_cast<std::size_t>(j);
      wh[j] = rule.weights[u] * h;
      turn[j] = lead.turn[u];
      v0[j] = lead.v0[u];
    }
    for (int j = 0; j < pairs; ++j) dh[j] = (0.5 - rule.nodes[static_cast<std::size_t>(j + 1)]) * h;
  }
};

/// The part of robot i's command that its law holds constant over the interval, by the
/// law's HoldPolicy: (cont-000) holds the feedback (Δv_i, Δω_i) and adds the exact v_0(t),
/// ω_0(t) at every node of (2) and in (1) (through the leader's D_j); the naive hold holds
/// the whole command of t_k, v_0 and ω_0 included.
template <Law L>
inline Velocity held_command(const ConsensusFeedback& fb, const LeaderBroadcast& at_sample) noexcept {
  constexpr HoldPolicy hold(L);
  return hold.holds_leader() ? hold.command(fb, at_sample, at_sample) : Velocity{fb.dv, fb.domega};
}

/// The quadrature (2) for one robot: (Δx_i, Δy_i) over the interval, from the held part
/// (dv, om) of its command (held_command) and its headings at both ends. Nodes c_0 = 0, c_{N−1} = 1;
/// the interior ones in symmetric pairs c_j = 1/2 − d_j, c_{N−1−j} = 1/2 + d_j (and
/// c = 1/2 when N is odd), so
///     e^{i θ_i(node j)} = e^{i θ_i(t_k)} · e^{i Δω h/2} · e^{∓ i Δω d_j h} · E_j,
/// while the ends are e^{i θ_i(t_k)}, kept from the last interval, and e^{i θ_i(t_{k+1})},
/// which robot i needs anyway for the x̃_i it broadcasts at t_{k+1}. With Taylor = true the
/// small rotations are the branch-free Taylor sums (valid while every angle is ≤ 1/4).
template <Law L, int N, bool Taylor>
inline void quadrature(const IntervalConstants<N>& c, double dv, double om, UnitComplex z0, UnitComplex z1,
                       double& dx, double& dy) noexcept {
  constexpr bool exact = !HoldPolicy(L).holds_leader();  // v_0, ω_0 exact between samples
  auto rot = [](double a) { return Taylor ? expi_taylor(a) : expi(a); };
  auto speed = [&](int j) { return c.wh[j] * (exact ? dv + c.v0[j] : dv); };
  double sx = speed(0) * z0.re + speed(N - 1) * z1.re;  // the two ends
  double sy = speed(0) * z0.im + speed(N - 1) * z1.im;
  if constexpr (N > 2) {
    const UnitComplex mid = z0 * rot(0.5 * c.h * om);
    auto node = [&](int j, const UnitComplex& z) {
      const UnitComplex a = exact ? z * c.turn[j] : z;
      const double v = speed(j);
      sx += v * a.re;
      sy += v * a.im;
    };
    for (int j = 0; j < IntervalConstants<N>::pairs; ++j) {
      const UnitComplex r = rot(om * c.dh[j]);
      node(j + 1, mid * conj(r));
      node(N - 2 - j, mid * r);
    }
    if constexpr (N % 2 == 1) node(N / 2, mid);
  }
  dx = sx;
  dy = sy;
}

/// The quadrature of a block of nv robots (structure of arrays), branch-free; returns the
/// largest small angle |Δω| h/2 of the block (the pairs' |Δω| d_j h are smaller), so the
/// caller knows whether the Taylor sums were valid for all of it. Built twice, for AVX2
/// (four lanes) and for baseline x86-64 (two), and picked for the CPU when the program
/// loads; without multiply-add contraction the lanes round the same either way.
template <Law L, int N>
__attribute__((target_clones("avx2", "default"))) double quadrature_block(
    const IntervalConstants<N>& c, int nv, const double* dv, const double* om, const double* z0r, const double* z0i,
    const double* c1, const double* s1, double* dx, double* dy) noexcept {
  double largest = 0.0;
#pragma omp simd reduction(max : largest)
  for (int r = 0; r < nv; ++r) {
    largest = std::max(largest, std::fabs(0.5 * c.h * om[r]));
    quadrature<L, N, true>(c, dv[r], om[r], {z0r[r], z0i[r]}, {c1[r], s1[r]}, dx[r], dy[r]);
  }
  return largest;
}

}  // namespace

template <Law L, int N, bool Noisy>
bool FleetEngine::update_range(std::size_t k, int begin, int end, double& max_half_turn) {
  // Robots go in blocks, copied into local arrays (structure of arrays): the new headings
  // by (1) at τ = h, their cos/sin in one batch (sincos_batch.hpp), then the quadrature (2)
  // in a loop the compiler vectorises. A block in which some small angle exceeds 1/4 (a
  // fast-turning robot or a long period) takes the scalar loop, with expi()'s fallback to
  // std::cos/std::sin; for every angle within 1/4 both loops do the same operations in the
  // same order, so the bits never depend on which loop ran (nor on the partition).
  const IntervalConstants<N> c(leader_at(k), rule());
  constexpr int kBlock = 64;
  alignas(64) double th[kBlock], dv[kBlock], om[kBlock], z0r[kBlock], z0i[kBlock], c1[kBlock], s1[kBlock],
      dx[kBlock], dy[kBlock], mx[kBlock], my[kBlock], nx[kBlock], ny[kBlock], nt[kBlock];
  const std::int64_t next = static_cast<std::int64_t>(k) + 1;
  RobotBroadcast* ring = past_.empty() ? nullptr
                                       : &past_[static_cast<std::size_t>(next % (lag_ + 1)) * (static_cast<std::size_t>(n_) + 1)];
  bool finite = true;
  Pose* poses = pose_.data();
  UnitComplex* heading = heading_.data();
  RobotBroadcast* sent = sent_.data();
  const ConsensusFeedback* fb = fb_.data();
  const ZigguratTable& normals = ziggurat_table();  // the sensing noise's (Noisy)
  for (int i0 = begin; i0 < end; i0 += kBlock) {
    const int nb = std::min(end - i0, kBlock), nv = (nb + 3) & ~3;  // lanes, padded to 4
    for (int r = 0; r < nv; ++r) {
      if (r < nb) {
        const int i = i0 + r;
        const Velocity held = held_command<L>(fb[i], c.at_sample);
        dv[r] = held.v;
        om[r] = held.omega;
        // (cont-000): θ_i(t_{k+1}) = θ_i(t_k) + Δω_i h + D; the naive hold: + (Δω_i + ω_0(t_k)) h
        th[r] = poses[i].theta + (om[r] * c.h + (HoldPolicy(L).holds_leader() ? 0.0 : c.dtheta));
        z0r[r] = heading[i].re, z0i[r] = heading[i].im;
      } else {
        dv[r] = om[r] = th[r] = z0i[r] = 0.0, z0r[r] = 1.0;
      }
    }
    sincos_batch(th, c1, s1, static_cast<std::size_t>(nb));
    for (int r = nb; r < nv; ++r) c1[r] = 1.0, s1[r] = 0.0;
    const double largest = quadrature_block<L, N>(c, nv, dv, om, z0r, z0i, c1, s1, dx, dy);
    max_half_turn = std::max(max_half_turn, largest);
    if (!(largest <= 0.25))
      for (int r = 0; r < nb; ++r)
        quadrature<L, N, false>(c, dv[r], om[r], {z0r[r], z0i[r]}, {c1[r], s1[r]}, dx[r], dy[r]);
    for (int r = 0; r < nb; ++r) {
      const int i = i0 + r;
      Pose& p = poses[i];
      p.theta = th[r];
      p.x += dx[r];
      p.y += dy[r];
      heading[i] = {c1[r], s1[r]};
      if constexpr (!Noisy) sent[i] = broadcast_of(p, c1[r], s1[r]);  // what robot i broadcasts at t_{k+1}
      finite = finite && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta);
    }
    if constexpr (Noisy) {  // it broadcasts (θ, x̃) of its measured pose
      // measured_pose(noise_, noise_key_[i], next, poses[i]), its normals a block at a time.
      const DrawKey* keys = &noise_key_[static_cast<std::size_t>(i0)];
      if (noise_.sigma_x > 0) channel_normals(normals, keys, next, 0, nx, static_cast<std::size_t>(nb));
      if (noise_.sigma_y > 0) channel_normals(normals, keys, next, 1, ny, static_cast<std::size_t>(nb));
      if (noise_.sigma_theta > 0) channel_normals(normals, keys, next, 2, nt, static_cast<std::size_t>(nb));
      for (int r = 0; r < nb; ++r) {
        const Pose& p = poses[i0 + r];
        mx[r] = noise_.sigma_x > 0 ? p.x + noise_.sigma_x * nx[r] : p.x;
        my[r] = noise_.sigma_y > 0 ? p.y + noise_.sigma_y * ny[r] : p.y;
        th[r] = noise_.sigma_theta > 0 ? p.theta + noise_.sigma_theta * nt[r] : p.theta;
      }
      if (noise_.sigma_theta > 0) sincos_batch(th, c1, s1, static_cast<std::size_t>(nb));
      for (int r = 0; r < nb; ++r) sent[i0 + r] = broadcast_of({mx[r], my[r], th[r]}, c1[r], s1[r]);
    }
    if (ring)
      for (int r = 0; r < nb; ++r) ring[i0 + r] = sent[i0 + r];
  }
  return finite;
}

template <Law L>
bool FleetEngine::update_range(std::size_t k, int begin, int end, double& max_half_turn) {
  return with_node_count(options_.quadrature_nodes,
                         [&]<int N>() {
                           return noise_key_.empty() ? update_range<L, N, false>(k, begin, end, max_half_turn)
                                                     : update_range<L, N, true>(k, begin, end, max_half_turn);
                         });
}

void FleetEngine::run(const Observer& observer) { run_until(num_intervals_, observer); }

std::string FleetEngine::divergence_message() const {
  return DivergenceRule{options_.divergence_bound}.message(time(), pose_);
}

void FleetEngine::run_until(std::size_t k_end, const Observer& observer) {
  if (k_end > num_intervals_) throw std::invalid_argument("FleetEngine: past t_final");
  if (diverged_ || k_end < k_) return;
  if (hold_.holds_leader()) run_impl<Law::naive_hold>(k_end, observer);
  else run_impl<Law::sampled>(k_end, observer);
}

template <Law L>
void FleetEngine::run_impl(std::size_t k_end, const Observer& observer) {
  // A thread gets at least kMinRobotsPerThread robots: below that, the barriers cost more
  // than the work they split. The partition never changes the bits (see the header).
  constexpr int kMinRobotsPerThread = 2048;
  const int threads = std::max(1, std::min(options_.threads, n_ / kMinRobotsPerThread));
  std::atomic<bool> bad{false}, stop{false};
  std::exception_ptr failure;
  std::barrier<> barrier(threads);
  const std::size_t k_start = k_;
  // A run resumed after run_until() starts at the sample the last one latched: its messages
  // went through the channel then, and are not sent again.
  const std::int64_t latched_before = latched_k_;
  std::int64_t latched_last = latched_k_;
  std::vector<TrafficCounts> counts(static_cast<std::size_t>(threads));

  std::vector<double> half_turns(static_cast<std::size_t>(threads), 0.0);
  auto body = [&](int t) {
    // Fixed partition: robots [begin, end) belong to thread t for the whole run.
    const int begin = 1 + static_cast<int>(static_cast<long long>(n_) * t / threads);
    const int end = 1 + static_cast<int>(static_cast<long long>(n_) * (t + 1) / threads);
    std::vector<ReceivedBroadcast> scratch(2 * max_in_degree_);  // two inboxes: latch_range_network
    double max_half_turn = 0.0;  // this thread's robots; combined after the run (a max: any order)
    struct Report {
      double& mine;
      double& out;
      ~Report() { out = mine; }
    } report{max_half_turn, half_turns[static_cast<std::size_t>(t)]};
    auto sync = [&] { if (threads > 1) barrier.arrive_and_wait(); };
    const DivergenceRule rule{options_.divergence_bound};
    for (std::size_t k = k_start;; ++k) {
      // The divergence rule on this thread's robots at sample k (every pose written).
      for (int i = begin; i < end; ++i)
        if (rule.breaks(pose_[static_cast<std::size_t>(i)], pose_[0])) bad = true;
      if (static_cast<std::int64_t>(k) > latched_before) {
        if (channel_) latch_range_network(k, begin, end, scratch, counts[static_cast<std::size_t>(t)]);
        else latch_range(k, begin, end, scratch);
        if (t == 0) latched_last = static_cast<std::int64_t>(k);
      }
      sync();  // every feedback of sample k is latched, every robot checked
      if (bad.load()) {  // sample k broke the rule: the run stops there, unobserved
        if (t == 0) {
          diverged_ = true;
          k_ = k;
          diverged_at_ = leader_at(k).broadcast.t;
        }
        break;
      }
      if (t == 0) {
        k_ = k;
        if (observer) {
          try {
            observer(*this, k);
          } catch (...) {
            failure = std::current_exception();
            stop = true;
          }
        }
      }
      if (k == k_end) break;
      if (observer) sync();  // the observer has read sample k
      if (stop.load()) break;
      update_range<L>(k, begin, end, max_half_turn);  // a pose not finite breaks the rule at k + 1
      if (t == 0) {  // node 0 is read in the latch phase only
        if (stepper_ && (k + 1) % kLeaderChunk == 0)  // interval k + 1 opens the next chunk
          stepper_->advance(leader_at(k), &stream_[(k + 1) % (2 * kLeaderChunk)],
                            std::min(kLeaderChunk, num_intervals_ - k));
        const LeaderInterval& next = leader_at(k + 1);
        pose_[0] = next.pose;
        sent_[0] = next.sent;
        if (!past_.empty()) past_[(k + 1) % static_cast<std::size_t>(lag_ + 1) * (static_cast<std::size_t>(n_) + 1)] = next.sent;
      }
      sync();  // every pose of sample k+1 is written
    }
  };
  if (threads == 1) {
    body(0);
  } else {
    std::vector<std::jthread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(body, t);
    body(0);
  }
  for (double h : half_turns) max_turn_ = std::max(max_turn_, 2 * h);
  latched_k_ = latched_last;
  for (const TrafficCounts& c : counts) {
    counts_.sent += c.sent, counts_.delivered += c.delivered, counts_.lost += c.lost, counts_.latched += c.latched;
    counts_.max_age_s = std::max(counts_.max_age_s, c.max_age_s);
  }
  if (failure) std::rethrow_exception(failure);
}

}  // namespace cotrack
