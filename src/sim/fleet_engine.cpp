#include "cotrack/sim/fleet_engine.hpp"

#include <algorithm>
#include <barrier>
#include <cmath>
#include <exception>
#include <stdexcept>
#include <string>
#include <thread>

namespace cotrack {

// ---- Gauss–Legendre ----------------------------------------------------------------

GaussLegendreRule GaussLegendreRule::of_order(int m) {
  if (m < 1 || m > 32) throw std::invalid_argument("Gauss-Legendre: order must be in 1..32");
  using R = long double;
  const R pi = 3.141592653589793238462643383279502884L;
  GaussLegendreRule rule;
  rule.nodes.resize(static_cast<std::size_t>(m));
  rule.weights.resize(static_cast<std::size_t>(m));
  for (int r = 0; r < m; ++r) {
    // Root r of P_m on [−1, 1], from the Chebyshev-like guess, by Newton's method.
    R x = std::cos(pi * (static_cast<R>(r) + 0.75L) / (static_cast<R>(m) + 0.5L));
    R dp = 1;
    for (int it = 0; it < 100; ++it) {
      R p0 = 1, p1 = x;
      for (int j = 2; j <= m; ++j) {
        const R p2 = ((2 * j - 1) * x * p1 - (j - 1) * p0) / j;
        p0 = p1, p1 = p2;
      }
      dp = m * (x * p1 - p0) / (x * x - 1);
      const R dx = p1 / dp;
      x -= dx;
      if (std::fabs(dx) < 1e-19L) break;
    }
    {  // derivative at the converged root for the weight
      R p0 = 1, p1 = x;
      for (int j = 2; j <= m; ++j) {
        const R p2 = ((2 * j - 1) * x * p1 - (j - 1) * p0) / j;
        p0 = p1, p1 = p2;
      }
      dp = m * (x * p1 - p0) / (x * x - 1);
    }
    const R w = 2 / ((1 - x * x) * dp * dp);
    // Map [−1, 1] → [0, 1], ascending: root r is the r-th largest x.
    const auto idx = static_cast<std::size_t>(m - 1 - r);
    rule.nodes[idx] = static_cast<double>((1 + x) / 2);
    rule.weights[idx] = static_cast<double>(w / 2);
  }
  return rule;
}

namespace {

/// B_nj = ∫_0^{at_n} ℓ_j(s) ds for the Lagrange basis ℓ_j on the nodes `interp` (long
/// double; a Gauss rule with as many points as nodes integrates the degree p−1 basis exactly).
std::vector<double> collocation_matrix(const std::vector<double>& at, const std::vector<long double>& interp) {
  using R = long double;
  const std::size_t m = at.size(), q = interp.size();
  const GaussLegendreRule g = GaussLegendreRule::of_order(static_cast<int>(q));
  std::vector<double> B(m * q);
  for (std::size_t n = 0; n < m; ++n) {
    for (std::size_t j = 0; j < q; ++j) {
      R sum = 0;
      for (std::size_t r = 0; r < q; ++r) {
        const R s = static_cast<R>(at[n]) * g.nodes[r];
        R l = 1;
        for (std::size_t p = 0; p < q; ++p)
          if (p != j) l *= (s - interp[p]) / (interp[j] - interp[p]);
        sum += static_cast<R>(g.weights[r]) * l;
      }
      B[n * q + j] = static_cast<double>(sum * at[n]);
    }
  }
  return B;
}

}  // namespace

std::size_t count_intervals(double period, double t_final) {
  if (!(period > 0) || !(t_final > 0) || !std::isfinite(period) || !std::isfinite(t_final))
    throw std::invalid_argument("count_intervals: period and t_final must be positive");
  auto k = static_cast<std::size_t>(std::ceil(t_final / period));
  while (k > 1 && static_cast<double>(k - 1) * period >= t_final) --k;
  while (static_cast<double>(k) * period < t_final) ++k;
  return std::max<std::size_t>(k, 1);
}

// ---- LeaderTrack -------------------------------------------------------------------

LeaderTrack::LeaderTrack(const LeaderReference& leader, double period, double t_final, int m)
    : num_intervals_(count_intervals(period, t_final)), m_(m), period_(period), t_final_(t_final),
      rule_(GaussLegendreRule::of_order(m)) {
  // ω0 is interpolated through its values at the interval's ends and at the m Gauss nodes
  // (a polynomial of degree m + 1), and that polynomial is integrated exactly: from 0 to
  // each node for the heading increments of (1), from 0 to 1 for θ0(t_{k+1}). The ends are
  // the broadcast values, shared by neighbouring intervals: per interval the leader costs
  // m + 1 evaluations of ω0 and of v0.
  std::vector<long double> X{0.0L};
  for (double c : rule_.nodes) X.push_back(c);
  X.push_back(1.0L);
  std::vector<double> at = rule_.nodes;
  at.push_back(1.0);
  const std::vector<double> B = collocation_matrix(at, X);
  const std::size_t q = X.size(), K = num_intervals_, mm = static_cast<std::size_t>(m);
  poses_.resize(K + 1);
  broadcast_.resize(K + 1);
  node_v0_.resize(K * mm);
  node_dth_.resize(K * mm);
  dth_.resize(K);
  std::vector<double> om(q);
  Pose p = leader.initial_pose();
  broadcast_[0] = {0.0, leader.v0(0.0), leader.omega0(0.0)};
  for (std::size_t k = 0; k < K; ++k) {
    const double t = time(k), h = length(k), t1 = time(k + 1);
    poses_[k] = p;
    broadcast_[k + 1] = {t1, leader.v0(t1), leader.omega0(t1)};
    om[0] = broadcast_[k].omega0;
    for (std::size_t n = 0; n < mm; ++n) om[n + 1] = leader.omega0(t + rule_.nodes[n] * h);
    om[q - 1] = broadcast_[k + 1].omega0;
    auto increment = [&](std::size_t row) {
      double d = 0;
      for (std::size_t j = 0; j < q; ++j) d += B[row * q + j] * om[j];
      return h * d;
    };
    dth_[k] = increment(mm);
    double sx = 0, sy = 0;
    for (std::size_t n = 0; n < mm; ++n) {
      const double d = increment(n);
      const double v = leader.v0(t + rule_.nodes[n] * h);
      node_dth_[k * mm + n] = d;
      node_v0_[k * mm + n] = v;
      // (2) with Δv = Δω = 0: the leader (re-01).
      sx += rule_.weights[n] * v * std::cos(p.theta + d);
      sy += rule_.weights[n] * v * std::sin(p.theta + d);
    }
    p.x += h * sx;
    p.y += h * sy;
    p.theta += dth_[k];
  }
  poses_[K] = p;
}

// ---- FleetEngine -------------------------------------------------------------------

FleetEngine::FleetEngine(std::shared_ptr<const LeaderTrack> track, Law law, Gains gains,
                         InAdjacency graph, std::vector<Pose> initial_shifted,
                         std::vector<Offset> offsets, FleetEngineOptions options)
    : track_(std::move(track)), law_(law), gains_(gains), graph_(std::move(graph)), options_(options),
      n_(graph_.num_robots) {
  if (!track_) throw std::invalid_argument("FleetEngine: no leader track");
  if (law == Law::continuous)
    throw std::invalid_argument("FleetEngine: the continuous law is integrated by simulate()");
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
  pose_.resize(static_cast<std::size_t>(n_) + 1);
  pose_[0] = track_->pose(0);
  std::copy(initial_shifted.begin(), initial_shifted.end(), pose_.begin() + 1);
  initial_shifted = {};
  fb_.resize(static_cast<std::size_t>(n_) + 1);
  if (!offsets.empty()) {
    offsets_.reserve(offsets.size() + 1);
    offsets_.push_back({});
    offsets_.insert(offsets_.end(), offsets.begin(), offsets.end());
  }
}

FleetEngine FleetEngine::from_scenario(const Scenario& s, FleetEngineOptions options,
                                       std::shared_ptr<const LeaderTrack> track) {
  if (!track)
    track = std::make_shared<LeaderTrack>(s.leader, s.controller.period_s, s.simulation.t_final_s,
                                          options.quadrature_nodes);
  else if (track->period() != s.controller.period_s || track->t_final() != s.simulation.t_final_s ||
           track->nodes() != options.quadrature_nodes)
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
  return FleetEngine(std::move(track), s.controller.law, s.controller.gains,
                     InAdjacency::from_digraph(s.graph), std::move(initial), std::move(offsets), options);
}

Pose FleetEngine::world_pose(int i) const noexcept {
  const Pose& p = pose_[static_cast<std::size_t>(i)];
  return offsets_.empty() ? p : unshift_by_offset(p, offsets_[static_cast<std::size_t>(i)]);
}

Velocity FleetEngine::input(int i) const {
  const LeaderBroadcast& b = track_->broadcast(k_);
  if (i == 0) return {b.v0, b.omega0};
  return law_ == Law::naive_hold ? naive_hold_law(latched(i), b) : sampled_law(latched(i), b);
}

std::size_t FleetEngine::memory_bytes() const noexcept {
  return pose_.capacity() * sizeof(Pose) + fb_.capacity() * sizeof(ConsensusFeedback) +
         offsets_.capacity() * sizeof(Offset) + graph_.row_start.capacity() * sizeof(std::uint32_t) +
         graph_.source.capacity() * sizeof(std::int32_t) + graph_.weight.capacity() * sizeof(double);
}

void FleetEngine::latch_range(std::size_t k, int begin, int end, std::vector<NeighbourPose>& scratch) {
  // Sampling instant t_k: every robot latches its consensus feedback from its LocalView,
  // by the core's per-robot law (cont-000).
  const LeaderBroadcast& b = track_->broadcast(k);
  const std::uint32_t* rs = graph_.row_start.data();
  const std::int32_t* src = graph_.source.data();
  const double* w = graph_.weight.data();
  const Pose* poses = pose_.data();
  for (int i = begin; i < end; ++i) {
    const std::uint32_t e0 = rs[i - 1], e1 = rs[i];
    const std::size_t deg = e1 - e0;
    if (scratch.size() < deg) scratch.resize(deg);
    for (std::uint32_t e = e0; e < e1; ++e) scratch[e - e0] = {w[e], poses[src[e]]};
    const LocalView view{poses[i], std::span<const NeighbourPose>(scratch.data(), deg), b, gains_};
    fb_[static_cast<std::size_t>(i)] = consensus_feedback(view);
  }
}

template <Law L>
bool FleetEngine::update_range(std::size_t k, int begin, int end) {
  // Nodes are symmetric about the midpoint: c_n = 1/2 + d_n, d_{m−1−n} = −d_n. With
  // θ_mid = θ_i(t_k) + Δω_i h/2, the angle of (1) at node n is
  //     a_n = θ_mid + Δω_i d_n h + [θ_0(t_k + c_n h) − θ_0(t_k)],
  // so e^{i a_n} = e^{i θ_mid} · e^{±i Δω_i |d_n| h} · E_n with the leader's E_n shared by
  // the fleet: per robot one sin/cos of θ_mid and ⌊m/2⌋ of the small angles Δω_i |d_n| h.
  const LeaderTrack& tr = *track_;
  const int m = tr.nodes(), half = m / 2;
  const double h = tr.length(k);
  double dh[16], wh[32], ec[32], es[32], v0[32];
  const std::span<const double> nv = tr.node_v0(k), nd = tr.node_dtheta0(k);
  for (int n = 0; n < m; ++n) {
    const auto u = static_cast<std::size_t>(n);
    wh[n] = tr.rule().weights[u] * h;
    v0[n] = nv[u];
    ec[n] = std::cos(nd[u]);  // E_n (could live in the track; m sin/cos per interval is nothing)
    es[n] = std::sin(nd[u]);
  }
  for (int p = 0; p < half; ++p)  // |d_n| h of the upper node m−1−p
    dh[p] = (tr.rule().nodes[static_cast<std::size_t>(m - 1 - p)] - 0.5) * h;
  const double dth_full = tr.dtheta0(k);
  const LeaderBroadcast& b = tr.broadcast(k);
  bool finite = true;
  Pose* poses = pose_.data();
  const ConsensusFeedback* fb = fb_.data();
  for (int i = begin; i < end; ++i) {
    Pose& p = poses[i];
    const ConsensusFeedback f = fb[i];
    // (cont-000): ω_i = Δω_i + ω_0(t), v_i = Δv_i + v_0(t); the naive hold freezes the
    // leader's part at t_k: ω_i = Δω_i + ω_0(t_k), v_i = Δv_i + v_0(t_k).
    const bool exact = L == Law::sampled;
    const double om = exact ? f.domega : f.domega + b.omega0;
    const double mid = p.theta + 0.5 * h * om;
    const double cm = std::cos(mid), sm = std::sin(mid);
    double sx = 0, sy = 0;
    auto node = [&](int n, double c, double s) {
      // e^{i θ_mid} (c + i s), then × E_n for the exact law
      double zc = cm * c - sm * s, zs = sm * c + cm * s;
      if (exact) {
        const double tc = zc * ec[n] - zs * es[n];
        zs = zs * ec[n] + zc * es[n];
        zc = tc;
      }
      const double v = wh[n] * (f.dv + (exact ? v0[n] : b.v0));
      sx += v * zc;  // (2)
      sy += v * zs;
    };
    for (int q = 0; q < half; ++q) {
      const double c = std::cos(om * dh[q]), s = std::sin(om * dh[q]);
      node(q, c, -s);
      node(m - 1 - q, c, s);
    }
    if (m % 2 == 1) node(half, 1.0, 0.0);
    p.theta += om * h + (exact ? dth_full : 0.0);  // (1) at τ = h
    p.x += sx;
    p.y += sy;
    finite = finite && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta);
  }
  return finite;
}

void FleetEngine::run(const Observer& observer) { run_until(track_->num_intervals(), observer); }

void FleetEngine::run_until(std::size_t k_end, const Observer& observer) {
  if (k_end > track_->num_intervals()) throw std::invalid_argument("FleetEngine: past t_final");
  if (diverged_ || k_end < k_) return;
  if (law_ == Law::naive_hold) run_impl<Law::naive_hold>(k_end, observer);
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

  auto body = [&](int t) {
    // Fixed partition: robots [begin, end) belong to thread t for the whole run.
    const int begin = 1 + static_cast<int>(static_cast<long long>(n_) * t / threads);
    const int end = 1 + static_cast<int>(static_cast<long long>(n_) * (t + 1) / threads);
    std::vector<NeighbourPose> scratch(8);
    auto sync = [&] { if (threads > 1) barrier.arrive_and_wait(); };
    for (std::size_t k = k_start;; ++k) {
      latch_range(k, begin, end, scratch);
      sync();  // every feedback of sample k is latched
      if (t == 0) {
        k_ = k;
        latched_ = true;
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
      if (!update_range<L>(k, begin, end)) bad = true;
      if (t == 0) pose_[0] = track_->pose(k + 1);  // node 0 is read in the latch phase only
      sync();  // every pose of sample k+1 is written
      if (bad.load()) {
        if (t == 0) {
          diverged_ = true;
          diverged_at_ = track_->time(k);
          k_ = k + 1;
        }
        break;
      }
    }
  };
  if (threads == 1) {
    body(0);
  } else {
    std::vector<std::jthread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(body, t);
    body(0);
  }
  if (failure) std::rethrow_exception(failure);
}

}  // namespace cotrack
