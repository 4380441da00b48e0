#pragma once
// The leader (re-01) over the sampling intervals of a run, with what the fleet engine needs.
//
// Sampling instants t_k = k·T0 (computed as k*period), k = 0..K, the last one t_K = t_final
// (K the smallest with K·T0 ≥ t_final, the core's convention); h_k = t_{k+1} − t_k. On each
// interval, with τ ∈ [0, h_k], the leader's heading and position are
//
//     θ_0(t_k + τ) = θ_0(t_k) + ∫_0^τ ω_0(t_k + s) ds,
//     x_0(t_{k+1}) = x_0(t_k) + ∫_0^{h_k} v_0(t_k + τ) cos θ_0(t_k + τ) dτ      (y: sin).
//
// The position integral is an n-point Gauss–Lobatto rule on the nodes t_k + c_j h_k,
// c_0 = 0 < c_1 < … < c_{n−1} = 1 (exact for polynomials of degree 2n − 3; n = 5, degree 7,
// by default). The rule includes both ends, and the ends are what a sampled-data loop has
// anyway: the leader's and every robot's heading at t_k and t_{k+1} are already known, and
// v_0, ω_0 at t_{k+1} are the next interval's first values. The heading increments
// D_j = θ_0(t_k + c_j h) − θ_0(t_k) come from ω_0 at the same n nodes, interpolated by a
// polynomial of degree n − 1 and integrated exactly (the collocation matrix
// B_jl = ∫_0^{c_j} ℓ_l; its last row is the Lobatto rule itself, so D = D_{n−1} is exact to
// degree 2n − 3 as well). An interval costs n − 1 new evaluations of v_0 and of ω_0.
//
// The fleet's robots turn with the leader: their headings at the nodes contain the same
// D_j, so each interval carries E_j = e^{i D_j} and v_0 at the nodes for all of them.
//
// LeaderStepper computes the intervals one after another (a run keeps two, O(1) memory);
// LeaderTrack stores all of them, for many runs that share one leader (a sweep's grid point).

#include <array>
#include <utility>
#include <cstddef>
#include <vector>

#include "cotrack/control/local_view.hpp"
#include "cotrack/leader/reference.hpp"
#include "cotrack/model/pose.hpp"
#include "cotrack/sim/sampling_grid.hpp"
#include "cotrack/sim/unit_complex.hpp"

namespace cotrack {

/// A quadrature rule on [0, 1]: nodes ascending, weights summing to 1.
struct QuadratureRule {
  std::vector<double> nodes;
  std::vector<double> weights;
  /// m-point Gauss–Legendre (exact to degree 2m − 1), 1 ≤ m ≤ 32: the roots of P_m.
  static QuadratureRule gauss_legendre(int m);
  /// n-point Gauss–Lobatto (exact to degree 2n − 3), 2 ≤ n ≤ 32: 0, 1 and the roots of
  /// P'_{n−1}. Both computed in long double by Newton's method.
  static QuadratureRule gauss_lobatto(int n);
};

/// Intervals a streamed leader computes at a time.
inline constexpr std::size_t kLeaderChunk = 64;

/// The range of n (Lobatto points per interval) the engine and the leader intervals support.
inline constexpr int kMinQuadratureNodes = 2;
inline constexpr int kMaxQuadratureNodes = 12;

/// Calls f.template operator()<N>() with N = n, for kMinQuadratureNodes ≤ n ≤ kMaxQuadratureNodes:
/// the engine's and the leader's loops over the nodes unroll for a compile-time N.
template <int N = kMinQuadratureNodes, class F>
decltype(auto) with_node_count(int n, F&& f) {
  if constexpr (N == kMaxQuadratureNodes) {
    return f.template operator()<N>();
  } else {
    return n == N ? f.template operator()<N>() : with_node_count<N + 1>(n, std::forward<F>(f));
  }
}

/// The leader at sample k and, for k < K, over the interval [t_k, t_{k+1}).
struct LeaderInterval {
  std::size_t k = 0;
  double h = 0.0;               ///< h_k (0 at k = K)
  Pose pose;                    ///< leader pose at t_k
  UnitComplex heading;          ///< e^{i θ_0(t_k)}
  RobotBroadcast sent;          ///< what the leader broadcasts at t_k: θ_0, x̃_0 (Tr-01)
  LeaderBroadcast broadcast;    ///< (t_k, v_0(t_k), ω_0(t_k))
  // The interval ahead (k < K):
  double dtheta = 0.0;          ///< D = θ_0(t_{k+1}) − θ_0(t_k)
  double dx = 0.0, dy = 0.0;    ///< x_0(t_{k+1}) − x_0(t_k), same for y
  UnitComplex next_heading;     ///< e^{i θ_0(t_{k+1})}
  double omega0_end = 0.0;      ///< ω_0(t_{k+1})
  std::array<double, kMaxQuadratureNodes> v0{};         ///< v_0(t_k + c_j h), j = 0..n−1
  std::array<UnitComplex, kMaxQuadratureNodes> turn{};  ///< E_j = e^{i D_j}
};

/// Computes the leader's intervals in order. Evaluates the leader's expressions, so one
/// stepper serves one thread at a time.
class LeaderStepper {
 public:
  LeaderStepper(const LeaderReference& leader, double period_s, double t_final_s, int quadrature_nodes = 5);

  std::size_t num_intervals() const noexcept { return num_intervals_; }
  int nodes() const noexcept { return m_; }
  double period() const noexcept { return period_; }
  double t_final() const noexcept { return t_final_; }
  const QuadratureRule& rule() const noexcept { return rule_; }
  /// t_k, k = 0..K (t_K = t_final).
  double time(std::size_t k) const noexcept { return k < num_intervals_ ? sample_time(k, period_) : t_final_; }

  /// Interval 0, from the leader's initial pose.
  LeaderInterval first() const;
  /// Intervals current.k + 1 … current.k + count into next[0 … count) (current.k + count ≤ K;
  /// `next` may not overlap `current`). In chunks, the intervals' headings get their cos/sin
  /// in one batch (sincos_batch.hpp); the bits do not depend on how a run is chunked.
  void advance(const LeaderInterval& current, LeaderInterval* next, std::size_t count = 1) const;
  void advance(const LeaderInterval& current, LeaderInterval& next) const { advance(current, &next, 1); }

 private:
  struct Start {  // the first interval of a chunk: what its predecessor leaves
    std::size_t k;
    Pose pose;
    UnitComplex heading;
    LeaderBroadcast broadcast;
  };
  template <int N> void fill(const Start& start, LeaderInterval* out, std::size_t count) const;

  Pose initial_pose_;
  ExpressionPair velocities_;  // (v_0, ω_0), one muparser pass per instant
  std::size_t num_intervals_ = 0;
  int m_ = 4;
  double period_ = 0, t_final_ = 0;
  QuadratureRule rule_;
  std::vector<double> B_;  // n × n collocation matrix: row j integrates ω_0 from t_k to node j
};

/// All intervals of a run, computed once and shared (read-only, any number of threads).
class LeaderTrack {
 public:
  LeaderTrack(const LeaderReference& leader, double period_s, double t_final_s, int quadrature_nodes = 5);

  std::size_t num_intervals() const noexcept { return intervals_.size() - 1; }
  int nodes() const noexcept { return m_; }
  double period() const noexcept { return period_; }
  double t_final() const noexcept { return t_final_; }
  const QuadratureRule& rule() const noexcept { return rule_; }
  /// Interval k = 0..K (k = K: the last sample only).
  const LeaderInterval& interval(std::size_t k) const noexcept { return intervals_[k]; }

 private:
  int m_ = 4;
  double period_ = 0, t_final_ = 0;
  QuadratureRule rule_;
  std::vector<LeaderInterval> intervals_;
};

}  // namespace cotrack
