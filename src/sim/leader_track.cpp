#include "cotrack/sim/leader_track.hpp"

#include <algorithm>

#include "cotrack/sim/sincos_batch.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

namespace cotrack {

// ---- quadrature rules --------------------------------------------------------------

namespace {

using R = long double;
constexpr R kPi = 3.141592653589793238462643383279502884L;

/// P_{d−1}(x), P_d(x) by the three-term recurrence.
std::pair<R, R> legendre(int d, R x) {
  R p0 = 1, p1 = x;
  if (d == 0) return {0, 1};
  for (int j = 2; j <= d; ++j) {
    const R p2 = ((2 * j - 1) * x * p1 - (j - 1) * p0) / j;
    p0 = p1, p1 = p2;
  }
  return {p0, p1};
}

struct LongRule {
  std::vector<R> nodes, weights;  // on [0, 1], ascending
};

LongRule legendre_rule(int m) {
  LongRule rule{std::vector<R>(static_cast<std::size_t>(m)), std::vector<R>(static_cast<std::size_t>(m))};
  for (int r = 0; r < m; ++r) {
    // Root r of P_m on [−1, 1], from the Chebyshev-like guess, by Newton's method.
    R x = std::cos(kPi * (static_cast<R>(r) + 0.75L) / (static_cast<R>(m) + 0.5L));
    auto derivative = [&] {
      const auto [p0, p1] = legendre(m, x);
      return std::pair<R, R>{p1, m * (x * p1 - p0) / (x * x - 1)};
    };
    for (int it = 0; it < 100; ++it) {
      const auto [p, dp] = derivative();
      const R dx = p / dp;
      x -= dx;
      if (std::fabs(dx) < 1e-19L) break;
    }
    const R dp = derivative().second;
    const auto idx = static_cast<std::size_t>(m - 1 - r);  // root r is the r-th largest x
    rule.nodes[idx] = (1 + x) / 2;
    rule.weights[idx] = 1 / ((1 - x * x) * dp * dp);  // 2/((1 − x²) P'_m²) on [−1, 1], halved
  }
  return rule;
}

LongRule lobatto_rule(int n) {
  // x_j = ±1 and the roots of P'_N, N = n − 1, by Newton's method on (1 − x²) P'_N(x) from
  // the Chebyshev–Gauss–Lobatto points cos(π j / N); weights 2 / (N (N + 1) P_N(x_j)²).
  const int N = n - 1;
  LongRule rule{std::vector<R>(static_cast<std::size_t>(n)), std::vector<R>(static_cast<std::size_t>(n))};
  for (int j = 0; j <= N; ++j) {
    R x = std::cos(kPi * j / N);
    if (j != 0 && j != N) {
      for (int it = 0; it < 100; ++it) {
        const auto [pm1, p] = legendre(N, x);
        // (x P_N − P_{N−1}) / ((N + 1) P_N) is the Newton step for (1 − x²) P'_N.
        const R dx = (x * p - pm1) / ((N + 1) * p);
        x -= dx;
        if (std::fabs(dx) < 1e-19L) break;
      }
    }
    const R p = legendre(N, x).second;
    const auto idx = static_cast<std::size_t>(N - j);  // ascending
    rule.nodes[idx] = (1 + x) / 2;
    rule.weights[idx] = 1 / (static_cast<R>(N) * (N + 1) * p * p);  // halved for [0, 1]
  }
  rule.nodes.front() = 0, rule.nodes.back() = 1;
  return rule;
}

QuadratureRule to_double(const LongRule& r) {
  QuadratureRule q;
  for (R x : r.nodes) q.nodes.push_back(static_cast<double>(x));
  for (R w : r.weights) q.weights.push_back(static_cast<double>(w));
  return q;
}

/// B_jl = ∫_0^{c_j} ℓ_l(s) ds for the Lagrange basis ℓ_l on the nodes c (long double; a
/// Gauss rule with as many points as nodes integrates the degree n − 1 basis exactly).
std::vector<double> collocation_matrix(const std::vector<R>& c) {
  const std::size_t n = c.size();
  const LongRule g = legendre_rule(static_cast<int>(n));
  std::vector<double> B(n * n);
  for (std::size_t j = 0; j < n; ++j) {
    for (std::size_t l = 0; l < n; ++l) {
      R sum = 0;
      for (std::size_t r = 0; r < n; ++r) {
        const R s = c[j] * g.nodes[r];
        R basis = 1;
        for (std::size_t p = 0; p < n; ++p)
          if (p != l) basis *= (s - c[p]) / (c[l] - c[p]);
        sum += g.weights[r] * basis;
      }
      B[j * n + l] = static_cast<double>(sum * c[j]);
    }
  }
  return B;
}

}  // namespace

QuadratureRule QuadratureRule::gauss_legendre(int m) {
  if (m < 1 || m > 32) throw std::invalid_argument("Gauss-Legendre: order must be in 1..32");
  return to_double(legendre_rule(m));
}

QuadratureRule QuadratureRule::gauss_lobatto(int n) {
  if (n < 2 || n > 32) throw std::invalid_argument("Gauss-Lobatto: order must be in 2..32");
  return to_double(lobatto_rule(n));
}

// ---- LeaderStepper -----------------------------------------------------------------


LeaderStepper::LeaderStepper(const LeaderReference& leader, double period, double t_final, int n)
    : initial_pose_(leader.initial_pose()),
      velocities_(leader.v0_expression(), leader.omega0_expression()),
      num_intervals_(count_intervals(period, t_final)), m_(n), period_(period),
      t_final_(t_final) {
  if (n < kMinQuadratureNodes || n > kMaxQuadratureNodes)
    throw std::invalid_argument("LeaderStepper: quadrature nodes must be in " + std::to_string(kMinQuadratureNodes) +
                                ".." + std::to_string(kMaxQuadratureNodes));
  // The rule and its collocation matrix depend on n only: computed (in long double) once
  // per process and node count, not once per run.
  struct Tables {
    QuadratureRule rule;
    std::vector<double> B;
  };
  static const std::array<Tables, kMaxQuadratureNodes + 1> tables = [] {
    std::array<Tables, kMaxQuadratureNodes + 1> t;
    for (int q = kMinQuadratureNodes; q <= kMaxQuadratureNodes; ++q) {
      const LongRule lobatto = lobatto_rule(q);
      t[static_cast<std::size_t>(q)] = {to_double(lobatto), collocation_matrix(lobatto.nodes)};
    }
    return t;
  }();
  rule_ = tables[static_cast<std::size_t>(n)].rule;
  B_ = tables[static_cast<std::size_t>(n)].B;
}

LeaderInterval LeaderStepper::first() const {
  double c = 1, s = 0;
  sincos_batch(&initial_pose_.theta, &c, &s, 1);  // like every later heading
  const auto [v, w] = velocities_(0.0);
  LeaderInterval iv;
  with_node_count(m_, [&]<int N>() { fill<N>({0, initial_pose_, {c, s}, {0.0, v, w}}, &iv, 1); });
  return iv;
}

void LeaderStepper::advance(const LeaderInterval& a, LeaderInterval* next, std::size_t count) const {
  if (count == 0) return;
  if (a.k + count > num_intervals_) throw std::invalid_argument("LeaderStepper: past the last sample");
  const std::size_t k = a.k + 1;
  const Start start{k, {a.pose.x + a.dx, a.pose.y + a.dy, a.pose.theta + a.dtheta}, a.next_heading,
                    {time(k), a.v0[static_cast<std::size_t>(m_ - 1)], a.omega0_end}};
  // With the node count a compile-time constant, the small loops below unroll.
  with_node_count(m_, [&]<int N>() { fill<N>(start, next, count); });
}

template <int N>
void LeaderStepper::fill(const Start& start, LeaderInterval* out, std::size_t count) const {
  const double* B = B_.data();
  constexpr std::size_t kBlock = 64;
  double theta1[kBlock], c1[kBlock], s1[kBlock];
  for (std::size_t c0 = 0; c0 < count; c0 += kBlock) {
    const std::size_t nb = std::min(kBlock, count - c0);
    // 1. Per interval: the broadcast at t_k (the predecessor's end values), v_0 and ω_0 at
    //    the nodes, the heading increments D_j by collocation, E_j = e^{i D_j}.
    for (std::size_t c = c0; c < c0 + nb; ++c) {
      LeaderInterval& iv = out[c];
      if (c == 0) {
        iv.k = start.k;
        iv.broadcast = start.broadcast;
        iv.pose.theta = start.pose.theta;
      } else {
        const LeaderInterval& prev = out[c - 1];
        iv.k = prev.k + 1;
        iv.broadcast = {time(iv.k), prev.v0[N - 1], prev.omega0_end};
        iv.pose.theta = prev.pose.theta + prev.dtheta;
      }
      iv.v0[0] = iv.broadcast.v0;
      iv.turn[0] = iv.turn[N - 1] = {};  // the ends: the robots' own headings
      if (iv.k >= num_intervals_) {  // the last sample: no interval ahead
        iv.h = iv.dtheta = 0.0;
        iv.omega0_end = iv.broadcast.omega0;
        iv.v0[N - 1] = iv.broadcast.v0;
      } else {
        const double t = time(iv.k), t1 = time(iv.k + 1), h = t1 - t;
        iv.h = h;
        double om[N];
        om[0] = iv.broadcast.omega0;
        for (int j = 1; j < N; ++j)  // node N − 1 is t_{k+1}: the next interval's start
          std::tie(iv.v0[j], om[j]) = velocities_(j + 1 == N ? t1 : t + rule_.nodes[j] * h);
        iv.omega0_end = om[N - 1];
        for (int j = 1; j < N; ++j) {
          double d = 0;
          for (int l = 0; l < N; ++l) d += B[j * N + l] * om[l];
          d *= h;
          if (j + 1 == N) iv.dtheta = d;
          else iv.turn[j] = expi(d);  // E_j at the interior nodes
        }
      }
      theta1[c - c0] = iv.pose.theta + iv.dtheta;  // θ_0(t_{k+1})
    }
    // 2. e^{i θ_0(t_{k+1})} of the whole block in one batch.
    sincos_batch(theta1, c1, s1, nb);
    // 3. The headings at t_k, the position increments by the Lobatto rule (re-01), the
    //    poses as a running sum and the broadcasts.
    for (std::size_t c = c0; c < c0 + nb; ++c) {
      LeaderInterval& iv = out[c];
      iv.next_heading = {c1[c - c0], s1[c - c0]};
      if (c == 0) {
        iv.heading = start.heading;
        iv.pose.x = start.pose.x, iv.pose.y = start.pose.y;
      } else {
        const LeaderInterval& prev = out[c - 1];
        iv.heading = prev.next_heading;
        iv.pose.x = prev.pose.x + prev.dx, iv.pose.y = prev.pose.y + prev.dy;
      }
      iv.sent = broadcast_of(iv.pose, iv.heading.re, iv.heading.im);
      double sx = rule_.weights[0] * iv.v0[0] * iv.heading.re + rule_.weights[N - 1] * iv.v0[N - 1] * iv.next_heading.re;
      double sy = rule_.weights[0] * iv.v0[0] * iv.heading.im + rule_.weights[N - 1] * iv.v0[N - 1] * iv.next_heading.im;
      for (int j = 1; j + 1 < N; ++j) {
        const UnitComplex z = iv.heading * iv.turn[j];
        sx += rule_.weights[j] * iv.v0[j] * z.re;
        sy += rule_.weights[j] * iv.v0[j] * z.im;
      }
      iv.dx = iv.h * sx;
      iv.dy = iv.h * sy;
    }
  }
}

// ---- LeaderTrack -------------------------------------------------------------------

LeaderTrack::LeaderTrack(const LeaderReference& leader, double period, double t_final, int m)
    : m_(m), period_(period), t_final_(t_final) {
  const LeaderStepper stepper(leader, period, t_final, m);
  rule_ = stepper.rule();
  intervals_.resize(stepper.num_intervals() + 1);
  intervals_[0] = stepper.first();
  stepper.advance(intervals_[0], intervals_.data() + 1, intervals_.size() - 1);
}

}  // namespace cotrack
