#pragma once
// The fleet engine: the sampled-data closed loop (SP-CL-00) of a large fleet, interval by
// interval, in closed form plus a Gauss–Legendre quadrature.
//
// ## Mathematics
//
// Sampling instants t_k = k·T0 (computed as k*period), the last interval ending at t_final.
// On [t_k, t_{k+1}), h_k = t_{k+1} − t_k, robot i applies (cont-000)
//
//     ω_i(t) = Δω_i + ω_0(t),   v_i(t) = Δv_i + v_0(t),
//     (Δv_i, Δω_i) = (−k_v e_x̃i(t_k), −k_ω e_θi(t_k))      — consensus_feedback() of the core,
//
// (or, for the naive hold of the Remark after Theorem 3, ω_i = Δω_i + ω_0(t_k),
// v_i = Δv_i + v_0(t_k)). With the leader's heading θ_0(t) = θ_0(t_k) + ∫_{t_k}^t ω_0, the
// unicycle (mb-01) of every (offset-shifted, Remark 1) robot integrates in closed form for
// the heading and as one smooth quadrature for the position, τ = t − t_k ∈ [0, h_k]:
//
//     θ_i(t_k + τ) = θ_i(t_k) + Δω_i τ + [θ_0(t_k + τ) − θ_0(t_k)]                     (1)
//     x_i(t_{k+1}) = x_i(t_k) + ∫_0^{h_k} (Δv_i + v_0(t_k + τ)) cos θ_i(t_k + τ) dτ     (2)
//     y_i(t_{k+1}) = y_i(t_k) + ∫_0^{h_k} (Δv_i + v_0(t_k + τ)) sin θ_i(t_k + τ) dτ
//
// (2) is evaluated by m-point Gauss–Legendre, exact for polynomials of degree 2m − 1, error
// O(h^{2m+1}) per interval; m = 4 by default (measured in tests/sim/fleet_engine_test.cpp and
// docs/performance.md: the error at t = 20 s is at rounding level, ~1e-13, on the paper
// scenario). The leader (re-01) is the same integral with Δv = Δω = 0; the heading
// increments θ_0(t_k + c_n h) − θ_0(t_k) at the m nodes and θ_0(t_{k+1}) − θ_0(t_k) come
// from ω_0 at the m nodes and both ends of the interval, interpolated by a polynomial of
// degree m + 1 and integrated exactly (the collocation matrix B_nj = ∫_0^{c_n} ℓ_j).
// The leader's track (poses at t_k, broadcast values, node values) does not depend on the
// followers, so it is computed once (LeaderTrack) and may be shared by many runs.
//
// ## Structure
//
// - poses in one contiguous array (index 0 the leader, then robots 1..N, offset-shifted),
//   latched feedback in another; in-neighbour lists in CSR (InAdjacency);
// - the per-robot law is the core's consensus_feedback() on the robot's LocalView, called
//   from a template loop (no virtual call per robot); the engine never re-implements it;
// - threads over robots with a fixed contiguous partition and a barrier between the latch
//   phase (reads every pose, writes own feedback) and the update phase (writes own pose).
//   Every robot's arithmetic is independent of the partition, so any thread count gives
//   the same bits.
//
// The continuous law (cont-00) is not the engine's business: closed_loop.cpp integrates it.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "cotrack/control/laws.hpp"
#include "cotrack/graph/generators.hpp"
#include "cotrack/leader/reference.hpp"
#include "cotrack/model/pose.hpp"
#include "cotrack/sim/scenario.hpp"

namespace cotrack {

/// m-point Gauss–Legendre rule on [0, 1]: nodes c_n ascending, weights summing to 1.
struct GaussLegendreRule {
  std::vector<double> nodes;
  std::vector<double> weights;
  /// Nodes and weights computed in long double by Newton's method on P_m, 1 ≤ m ≤ 32.
  static GaussLegendreRule of_order(int m);
};

struct FleetEngineOptions {
  int threads = 1;           ///< ≥ 1; robots are split into `threads` contiguous ranges
  int quadrature_nodes = 4;  ///< m of (2)
};

/// The leader over all sampling intervals of a run, with the values the fleet needs.
class LeaderTrack {
 public:
  /// Intervals [t_k, t_{k+1}) with t_k = k·period, the last one ending at t_final.
  LeaderTrack(const LeaderReference& leader, double period, double t_final, int quadrature_nodes = 4);

  std::size_t num_intervals() const noexcept { return num_intervals_; }
  int nodes() const noexcept { return m_; }
  double period() const noexcept { return period_; }
  double t_final() const noexcept { return t_final_; }
  /// t_k, k = 0..K (t_K = t_final).
  double time(std::size_t k) const noexcept { return k < num_intervals_ ? static_cast<double>(k) * period_ : t_final_; }
  double length(std::size_t k) const noexcept { return time(k + 1) - time(k); }
  /// Leader pose at t_k, k = 0..K.
  const Pose& pose(std::size_t k) const noexcept { return poses_[k]; }
  /// (t_k, v0(t_k), ω0(t_k)), k = 0..K.
  const LeaderBroadcast& broadcast(std::size_t k) const noexcept { return broadcast_[k]; }
  /// v0 at the m nodes of interval k.
  std::span<const double> node_v0(std::size_t k) const noexcept { return {&node_v0_[k * m_], static_cast<std::size_t>(m_)}; }
  /// θ0(t_k + c_n h_k) − θ0(t_k) at the m nodes of interval k.
  std::span<const double> node_dtheta0(std::size_t k) const noexcept { return {&node_dth_[k * m_], static_cast<std::size_t>(m_)}; }
  /// θ0(t_{k+1}) − θ0(t_k).
  double dtheta0(std::size_t k) const noexcept { return dth_[k]; }
  const GaussLegendreRule& rule() const noexcept { return rule_; }

 private:
  std::size_t num_intervals_ = 0;
  int m_ = 4;
  double period_ = 0, t_final_ = 0;
  GaussLegendreRule rule_;
  std::vector<Pose> poses_;
  std::vector<LeaderBroadcast> broadcast_;
  std::vector<double> node_v0_, node_dth_, dth_;
};

/// Number of sampling intervals of [0, t_final] with period T0 (the core's convention:
/// the smallest K with K·T0 ≥ t_final).
std::size_t count_intervals(double period, double t_final);

class FleetEngine {
 public:
  /// `initial` holds the offset-shifted initial poses of robots 1..N (size N) and
  /// `offsets` their formation offsets (empty: all zero, then no offset array is kept).
  /// The law must be sampled or naive-hold (std::invalid_argument otherwise).
  FleetEngine(std::shared_ptr<const LeaderTrack> track, Law law, Gains gains, InAdjacency graph,
              std::vector<Pose> initial_shifted, std::vector<Offset> offsets = {},
              FleetEngineOptions options = {});

  /// The scenario's fleet; builds its own LeaderTrack unless one is given (it must match
  /// the scenario's period, t_final and the options' node count).
  static FleetEngine from_scenario(const Scenario& s, FleetEngineOptions options = {},
                                   std::shared_ptr<const LeaderTrack> track = nullptr);

  /// Called at every sample k = 0..K with the poses at t_k and the feedback latched there.
  using Observer = std::function<void(const FleetEngine&, std::size_t k)>;

  /// Runs every interval of the track (once per engine). At t_K = t_final the feedback is
  /// latched once more, as the core does for its last output. Stops early (diverged()) if
  /// a pose stops being finite.
  void run(const Observer& observer = {});
  /// Runs intervals up to sample k_end only (k_end ≤ K); the observer sees k = 0..k_end.
  void run_until(std::size_t k_end, const Observer& observer = {});

  int num_robots() const noexcept { return n_; }
  const LeaderTrack& track() const noexcept { return *track_; }
  Law law() const noexcept { return law_; }
  /// Current sample index and time.
  std::size_t sample() const noexcept { return k_; }
  double time() const noexcept { return track_->time(k_); }
  /// Offset-shifted pose of node i (0 = leader, 1..N robots).
  const Pose& shifted_pose(int i) const noexcept { return pose_[static_cast<std::size_t>(i)]; }
  std::span<const Pose> shifted_poses() const noexcept { return pose_; }
  /// World pose of node i (offset added back).
  Pose world_pose(int i) const noexcept;
  /// The feedback latched at the current sample (robot i = 1..N).
  const ConsensusFeedback& latched(int i) const noexcept { return fb_[static_cast<std::size_t>(i)]; }
  /// The command of robot i at the current sample: the core's sampled_law / naive_hold_law.
  Velocity input(int i) const;
  bool diverged() const noexcept { return diverged_; }
  /// Time of the last finite sample when diverged.
  double diverged_at() const noexcept { return diverged_at_; }
  /// Bytes held by the engine's arrays (for the memory budget of docs/performance.md).
  std::size_t memory_bytes() const noexcept;

 private:
  template <Law L> void run_impl(std::size_t k_end, const Observer& observer);
  void latch_range(std::size_t k, int begin, int end, std::vector<NeighbourPose>& scratch);
  template <Law L> bool update_range(std::size_t k, int begin, int end);

  std::shared_ptr<const LeaderTrack> track_;
  Law law_;
  Gains gains_;
  InAdjacency graph_;
  FleetEngineOptions options_;
  int n_ = 0;
  std::vector<Pose> pose_;              // 0 = leader, 1..N shifted
  std::vector<ConsensusFeedback> fb_;   // 0 unused
  std::vector<Offset> offsets_;         // empty or size N+1 (0 = leader, zero)
  std::size_t k_ = 0;
  bool latched_ = false;                // fb_ holds the feedback of sample k_
  bool diverged_ = false;
  double diverged_at_ = 0.0;
};

}  // namespace cotrack
