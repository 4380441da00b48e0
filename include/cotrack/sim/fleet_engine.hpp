#pragma once
// The fleet engine: the sampled-data closed loop (SP-CL-00) of a large fleet, interval by
// interval, in closed form plus a Gauss–Lobatto quadrature.
//
// ## Mathematics
//
// On [t_k, t_{k+1}), h = t_{k+1} − t_k (leader_track.hpp), robot i applies (cont-000)
//
//     ω_i(t) = Δω_i + ω_0(t),   v_i(t) = Δv_i + v_0(t),
//     (Δv_i, Δω_i) = (−k_v e_x̃i(t_k), −k_ω e_θi(t_k))      — consensus_feedback() of the core,
//
// (or, for the naive hold of the Remark after Theorem 3, ω_i = Δω_i + ω_0(t_k),
// v_i = Δv_i + v_0(t_k)). The unicycle (mb-01) of every (offset-shifted, Remark 1) robot
// then integrates in closed form for the heading and as one smooth quadrature for the
// position, τ = t − t_k ∈ [0, h]:
//
//     θ_i(t_k + τ) = θ_i(t_k) + Δω_i τ + [θ_0(t_k + τ) − θ_0(t_k)]                     (1)
//     x_i(t_{k+1}) = x_i(t_k) + ∫_0^h (Δv_i + v_0(t_k + τ)) cos θ_i(t_k + τ) dτ         (2)
//     y_i(t_{k+1}) = y_i(t_k) + ∫_0^h (Δv_i + v_0(t_k + τ)) sin θ_i(t_k + τ) dτ
//
// (2) is evaluated by the n-point Gauss–Lobatto rule of leader_track.hpp, error
// O(h^{2n−1}) per interval; n = 5 by default (docs/performance.md: rounding level, ~1e-13
// at t = 20 s). Its nodes include both ends, and the interior ones pair up symmetrically
// about the midpoint, c = 1/2 ± d_j, so the heading at a node is, by (1),
//
//     e^{i θ_i(t_k + c h)} = e^{i θ_i(t_k)} · e^{i Δω_i h/2} · e^{± i Δω_i d_j h} · E_j,
//
// with E_j = e^{i D_j} of the leader, shared by the fleet, while at the ends it is
// e^{i θ_i(t_k)}, kept from the last interval, and e^{i θ_i(t_{k+1})}. So a robot needs one
// cos/sin of its heading per interval — of θ_i(t_{k+1}), which also gives the x̃_i it
// broadcasts at the next sample — and 1 + ⌊(n − 2)/2⌋ rotations by small angles
// (unit_complex.hpp): 2 for n = 5.
//
// ## Structure
//
// - poses in one contiguous array (index 0 the leader, then robots 1..N, offset-shifted),
//   beside it e^{iθ_i}, the broadcasts (θ_i, x̃_i) and the latched feedback; in-neighbour
//   lists in CSR (InAdjacency);
// - the per-robot law is the core's consensus_feedback() on the robot's LocalView, inline
//   from control/laws.hpp (no virtual call per robot); the engine never re-implements it;
// - threads over robots with a fixed contiguous partition and a barrier between the latch
//   phase (reads every broadcast, writes own feedback) and the update phase (writes own
//   pose and broadcast). Every robot's arithmetic is independent of the partition, so any
//   thread count gives the same bits;
// - the leader comes from a shared LeaderTrack, or is stepped along with the fleet;
// - how a law holds its command between samples is the core's HoldPolicy
//   (control/robot_controller.hpp): (cont-000) holds (Δv_i, Δω_i) and adds the exact
//   v_0(t), ω_0(t); the naive hold holds v_0, ω_0 of t_k as well.
//
// ## Imperfections (sim/imperfections.hpp)
//
// Delay, loss and sensing noise only change what a robot latches at t_k, so (1) and (2)
// hold unchanged between samples. The engine runs them exactly as the general simulator
// (closed_loop.cpp) does, from the same pure draws of sim/channel.hpp, so any thread count
// gives the same bits:
//
// - at t_k every node j broadcasts message k on each out-edge j → i; the channel loses it
//   or delivers it at t_k + d (Channel::transmit, the same double arithmetic);
// - robot i latches, per in-edge, the newest message m ≤ k that was not lost and has
//   arrived_by(t_m + d_m, t_k); it keeps the last one it got while nothing newer arrives.
//   A neighbour not heard yet is left out of the sums, which run over the heard in-edges in
//   CSR order, exactly as RobotController sums them. A node's broadcasts of the last
//   L + 1 samples are kept in a ring, L = ⌈max delay / T0⌉ (a message is at most L samples
//   late), and each in-edge keeps the message it latched and its index in one LatchTable
//   (control/latch_table.hpp), the controllers' rule: receive_current for a message of t_k
//   (branch-free under Bernoulli loss), receive_newest_arrived over the ring with a delay;
// - with sensing noise, robot i's broadcast and its own feedback use its measured pose
//   measured_pose(noise, seed, i, k, true shifted pose); its true pose integrates on;
// - Gilbert–Elliott loss keeps its chain per edge (GilbertElliottLink).
//
// What the engine cannot run exactly it refuses, naming the scenario key
// (fleet_engine_refusal): Kanayama's law (controller.law), event-triggered broadcasting
// (controller.trigger), network.compensation, clocks
// (asynchronous sampling), graph.schedule and differential-drive bases (drive). The general
// simulator runs those.
//
// The continuous law (cont-00) is not the engine's business: closed_loop.cpp integrates it.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "cotrack/control/latch_table.hpp"
#include "cotrack/control/laws.hpp"
#include "cotrack/control/robot_controller.hpp"
#include "cotrack/graph/generators.hpp"
#include "cotrack/leader/reference.hpp"
#include "cotrack/model/pose.hpp"
#include "cotrack/sim/channel.hpp"
#include "cotrack/sim/imperfections.hpp"
#include "cotrack/sim/leader_track.hpp"
#include "cotrack/sim/run_contract.hpp"  // NodeTraffic
#include "cotrack/sim/sampling_grid.hpp"
#include "cotrack/sim/scenario.hpp"
#include "cotrack/sim/unit_complex.hpp"

namespace cotrack {

struct FleetEngineOptions {
  /// ≥ 1. Robots are split into contiguous ranges, one per thread, of at least 2048
  /// robots (below that the barriers cost more than the work they split).
  int threads = 1;
  int quadrature_nodes = 5;  ///< n, Lobatto points of (2), kMinQuadratureNodes..kMaxQuadratureNodes
  /// network.delay, network.loss and sensing.noise (the rest is refused, see
  /// fleet_engine_refusal); all off by default: the ideal loop.
  Imperfections imperfections = {};
  std::uint64_t seed = 0;  ///< of the imperfections' draws (the scenario's `seed`)
  /// The divergence rule's bound (sim/divergence.hpp; the scenario's
  /// simulation.divergence_bound): the run stops at the first sample that breaks it.
  double divergence_bound = 1e6;
};

/// A scenario key the fleet engine cannot run exactly, and why.
struct EngineRefusal {
  std::string key;
  std::string reason;
};

/// The first imperfection the engine cannot run exactly (network.compensation, clocks,
/// graph.schedule), or nothing. The engine's constructors throw it as an InputError naming
/// the key; the general simulator (simulate()) runs every one of them.
std::optional<EngineRefusal> fleet_engine_refusal(const Imperfections& imperfections);

/// The same for a whole scenario: first Kanayama's law (`controller.law`: the engine inlines the
/// paper's laws only), then a trigger (`controller.trigger`), then a differential-drive base (`drive`: the engine's
/// closed-form intervals assume the law's command is applied as it is, a saturated one is
/// not), then its imperfections.
std::optional<EngineRefusal> fleet_engine_refusal(const Scenario& scenario);

class FleetEngine {
 public:
  /// `initial_shifted` holds the offset-shifted initial poses of robots 1..N (size N) and
  /// `offsets` their formation offsets (empty: all zero, then no offset array is kept).
  /// The law must be sampled or naive-hold (std::invalid_argument otherwise). The leader
  /// comes from `track` (shared, its node count wins over the options'). An imperfection
  /// the engine cannot run exactly throws InputError naming its key (fleet_engine_refusal).
  FleetEngine(std::shared_ptr<const LeaderTrack> track, Law law, Gains gains, InAdjacency graph,
              std::vector<Pose> initial_shifted, std::vector<Offset> offsets = {},
              FleetEngineOptions options = {});
  /// Same, the leader stepped along with the fleet (no stored track).
  FleetEngine(const LeaderReference& leader, double period_s, double t_final_s, Law law, Gains gains,
              InAdjacency graph, std::vector<Pose> initial_shifted, std::vector<Offset> offsets = {},
              FleetEngineOptions options = {});

  /// The scenario's fleet, its imperfections and seed (they replace the options'); steps
  /// its own leader unless a track is given (it must match the scenario's period, t_final
  /// and the options' node count). InputError naming the scenario's file and key for an
  /// imperfection the engine cannot run.
  static FleetEngine from_scenario(const Scenario& s, FleetEngineOptions options = {},
                                   std::shared_ptr<const LeaderTrack> track = nullptr);

  /// Called at every sample k = 0..K with the poses at t_k and the feedback latched there.
  using Observer = std::function<void(const FleetEngine&, std::size_t k)>;

  /// Runs every interval (once per engine). At t_K = t_final the feedback is latched once
  /// more, as the core does for its last output. Stops early (diverged()) at the first
  /// sample that breaks the divergence rule (sim/divergence.hpp), before the observer sees it.
  void run(const Observer& observer = {});
  /// Runs intervals up to sample k_end only (k_end ≤ K); the observer sees k = 0..k_end.
  void run_until(std::size_t k_end, const Observer& observer = {});

  int num_robots() const noexcept { return n_; }
  Law law() const noexcept { return hold_.law(); }
  HoldPolicy hold() const noexcept { return hold_; }
  std::size_t num_intervals() const noexcept { return num_intervals_; }
  /// Current sample index and time.
  std::size_t sample() const noexcept { return k_; }
  double time() const noexcept { return leader().broadcast.t; }
  /// The leader at the current sample (its pose, broadcast and the interval ahead).
  const LeaderInterval& leader() const noexcept { return leader_at(k_); }
  /// Offset-shifted pose of node i (0 = leader, 1..N robots).
  const Pose& shifted_pose(int i) const noexcept { return pose_[static_cast<std::size_t>(i)]; }
  std::span<const Pose> shifted_poses() const noexcept { return pose_; }
  /// World pose of node i (offset added back).
  Pose world_pose(int i) const noexcept;
  /// What node i broadcast at the current sample: θ_i, x̃_i (of its measured pose, with
  /// sensing noise).
  const RobotBroadcast& sent(int i) const noexcept { return sent_[static_cast<std::size_t>(i)]; }
  /// The feedback latched at the current sample (robot i = 1..N).
  const ConsensusFeedback& latched(int i) const noexcept { return fb_[static_cast<std::size_t>(i)]; }
  /// The command of robot i at the current sample, by the law's HoldPolicy.
  Velocity input(int i) const;
  /// The network's traffic so far, in total over every node, as SimulationReport::total of
  /// the general simulator: messages sent (one per out-edge and sample, the leader's
  /// included), delivered and lost, samples (latches of the robots plus the leader's
  /// broadcasts), messages latched and their age t_k − t_m (mean, max). The same for any
  /// thread count.
  NodeTraffic traffic() const;
  bool diverged() const noexcept { return diverged_; }
  /// When diverged: the time of the sample that broke the rule (the current one).
  double diverged_at() const noexcept { return diverged_at_; }
  /// When diverged: what broke the rule, one sentence (DivergenceRule::message).
  std::string divergence_message() const;
  /// The largest angle any robot's heading turned against the leader's within one interval
  /// so far, |Δω_i| h (for the naive hold |ω_i| h). The quadrature (2) is at rounding level
  /// while it stays below about 0.5 rad; its error grows like its 8th power (at 1.5 rad it
  /// is about 1e-9; docs/performance.md).
  double max_turn_per_interval() const noexcept { return max_turn_; }
  /// Bytes held by the engine's per-robot and per-edge arrays (docs/performance.md).
  std::size_t memory_bytes() const noexcept;

 private:
  FleetEngine(std::shared_ptr<const LeaderTrack> track, std::optional<LeaderStepper> stepper, Law law,
              Gains gains, InAdjacency graph, std::vector<Pose> initial_shifted, std::vector<Offset> offsets,
              FleetEngineOptions options);
  const LeaderInterval& leader_at(std::size_t k) const noexcept {
    return track_ ? track_->interval(k) : stream_[k % (2 * kLeaderChunk)];
  }
  const QuadratureRule& rule() const noexcept { return track_ ? track_->rule() : stepper_->rule(); }
  /// Per-thread counts of the network, merged after a run (integers and a max: any order).
  struct TrafficCounts {
    std::uint64_t sent = 0, delivered = 0, lost = 0, latched = 0;
    double max_age_s = 0.0;
  };
  double sample_time(std::int64_t k) const noexcept {
    return grid_time(static_cast<std::size_t>(k), num_intervals_, period_, t_final_);
  }
  void set_broadcast(std::int64_t k, int i, const Pose& truth, double c, double s) noexcept;
  template <Law L> void run_impl(std::size_t k_end, const Observer& observer);
  void latch_range(std::size_t k, int begin, int end, std::vector<ReceivedBroadcast>& scratch);
  void latch_range_network(std::size_t k, int begin, int end, std::vector<ReceivedBroadcast>& scratch,
                           TrafficCounts& counts);
  template <Law L> bool update_range(std::size_t k, int begin, int end, double& max_half_turn);
  template <Law L, int N, bool Noisy> bool update_range(std::size_t k, int begin, int end, double& max_half_turn);

  std::shared_ptr<const LeaderTrack> track_;  // or, when null:
  std::optional<LeaderStepper> stepper_;      // fills stream_ a chunk ahead, or:
  std::vector<LeaderInterval> stream_;        // a ring of two chunks of intervals
  std::size_t num_intervals_ = 0;
  double period_ = 0.0, t_final_ = 0.0;
  HoldPolicy hold_;
  Gains gains_;
  InAdjacency graph_;
  FleetEngineOptions options_;
  int n_ = 0;
  std::size_t max_in_degree_ = 0;
  std::vector<Pose> pose_;              // 0 = leader, 1..N shifted
  std::vector<UnitComplex> heading_;    // e^{iθ} of pose_
  std::vector<RobotBroadcast> sent_;    // (θ, x̃) of pose_
  std::vector<ConsensusFeedback> fb_;   // 0 unused
  std::vector<Offset> offsets_;         // empty or size N+1 (0 = leader, zero)
  // Imperfections (empty arrays when off):
  SensingNoise noise_;
  std::vector<DrawKey> noise_key_;      // per node (0 unused), with sensing noise
  std::optional<Channel> channel_;      // with delay or loss
  int lag_ = 0;                         // L: a message arrives at most L samples late
  LatchTable latch_;                    // per in-edge, CSR order: the message held, its index
  std::vector<DrawKey> loss_key_;       // per in-edge: its loss draws' key (contiguous: batched)
  std::vector<EdgeDraws> draws_;        // per edge, with Gilbert–Elliott loss, a non-constant
                                        // delay or per-edge losses (else loss_key_[e] is all)
  std::vector<GilbertElliottLink> links_;  // per edge, Gilbert–Elliott loss
  std::vector<double> arrival_;         // per edge, ring of L + 1 (delay): arrival, +inf if lost
  std::vector<RobotBroadcast> past_;    // ring of L + 1 samples × (N + 1) broadcasts (delay)
  std::vector<double> age_sum_;         // per robot: latched messages' ages, summed
  std::int64_t latched_k_ = -1;         // the last sample latched
  TrafficCounts counts_;
  std::size_t k_ = 0;
  bool diverged_ = false;
  double diverged_at_ = 0.0;
  double max_turn_ = 0.0;
};

}  // namespace cotrack
