#pragma once
// The imperfections of a real fleet, as plain data of a scenario (docs/scenario-format.md,
// docs/robustness.md). All are off by default; with none on, a run is the paper's ideal loop.
//
// - network.delay: every message (the robots' broadcasts and the leader's broadcast of its
//   own pose) arrives d after it was sent, d constant or uniform in [a, b], drawn per message.
// - network.loss: every message is lost with probability p (Bernoulli, drawn per message), or
//   by a Gilbert–Elliott chain per edge: a good and a bad state, p_gb = P(good → bad) and
//   p_bg = P(bad → good) per message sent on that edge, loss probability loss_good / loss_bad
//   in each state.
// - network.compensation: `leader` advances each latched message from its send time to the
//   latching instant by the leader's known motion (v0, ω0), see control/robot_controller.hpp.
// - sensing.noise: Gaussian noise (σ_x, σ_y, σ_θ) on each robot's measured pose, drawn per
//   sample; the measured pose is what the robot broadcasts and what enters its own feedback.
// - clocks: robot i samples at t_k^i = φ_i + k·T0·(1 + ρ_i·1e-6) + σ_i·n_k (n_k standard
//   normal per instant), with phase φ_i, drift ρ_i (ppm) and jitter σ_i (s) given per robot or
//   drawn from the seed. The leader's clock is the reference: t_k^0 = k·T0.
// - graph.schedule: the graph changes with time: a list of modes (each a set of edges from a
//   time on, optionally repeated with a period), or random link failures, where each edge of
//   the scenario's graph is up or down as a two-state continuous-time Markov chain with the
//   given mean up and down times.
//
// One top-level `seed` drives everything random. Every draw is a pure function of the seed and
// of what it is for (sender, receiver, sample index), so the same seed gives the same bits in
// any engine and with any thread count (sim/channel.hpp).

#include <cstdint>
#include <optional>
#include <vector>

#include "cotrack/graph/digraph.hpp"

namespace cotrack {

/// A number drawn per use: constant (lo == hi) or uniform in [lo, hi].
struct UniformRange {
  double lo = 0.0;
  double hi = 0.0;
  bool constant() const noexcept { return lo == hi; }
};

struct GilbertElliott {
  double p_gb = 0.0;       ///< P(good → bad) per message on the edge
  double p_bg = 1.0;       ///< P(bad → good) per message on the edge
  double loss_good = 0.0;  ///< loss probability in the good state
  double loss_bad = 1.0;   ///< loss probability in the bad state
};

enum class LossModel { none, bernoulli, gilbert_elliott };
enum class Compensation { none, leader };

/// The loss probability of one edge, overriding the fleet-wide model on it.
struct EdgeLoss {
  int from = 0;
  int to = 0;
  double probability = 0.0;
};

struct NetworkSpec {
  UniformRange delay_s;              ///< {0, 0}: no delay
  LossModel loss_model = LossModel::none;
  double loss_probability = 0.0;     ///< Bernoulli p
  GilbertElliott gilbert_elliott;    ///< when loss_model == gilbert_elliott
  Compensation compensation = Compensation::none;
  std::vector<EdgeLoss> edge_loss;   ///< per-edge Bernoulli loss, in place of the model there

  bool has_delay() const noexcept { return delay_s.hi > 0.0; }
  bool has_loss() const noexcept { return loss_model != LossModel::none || !edge_loss.empty(); }
  bool ideal() const noexcept { return !has_delay() && !has_loss() && compensation == Compensation::none; }
};

/// σ of the Gaussian noise on a robot's measured pose (metres, metres, radians).
struct SensingNoise {
  double sigma_x = 0.0;
  double sigma_y = 0.0;
  double sigma_theta = 0.0;
  bool any() const noexcept { return sigma_x > 0.0 || sigma_y > 0.0 || sigma_theta > 0.0; }
};

/// One robot's clock: t_k = phase + k·T0·(1 + drift_ppm·1e-6) + jitter·n_k.
struct RobotClock {
  double phase_s = 0.0;
  double drift_ppm = 0.0;
  double jitter_s = 0.0;
  bool ideal() const noexcept { return phase_s == 0.0 && drift_ppm == 0.0 && jitter_s == 0.0; }
};

/// Asynchronous sampling. `robots[i-1]` is robot i's clock, resolved when the scenario is
/// loaded (given per robot, or drawn from the seed by sim/clock_draws.hpp); empty: every
/// clock ideal.
struct ClocksSpec {
  std::vector<RobotClock> robots;
  bool ideal() const noexcept {
    for (const RobotClock& c : robots)
      if (!c.ideal()) return false;
    return true;
  }
};

/// From `from_s` on (until the next mode), the graph has exactly these edges.
struct GraphMode {
  double from_s = 0.0;
  std::vector<Edge> edges;
};

/// Each edge of the scenario's graph fails and recovers as a two-state Markov chain.
struct LinkFailures {
  double mean_up_s = 0.0;
  double mean_down_s = 0.0;
};

struct GraphSchedule {
  std::vector<GraphMode> modes;        ///< in time order, the first from 0; empty: static graph
  std::optional<double> repeat_s;      ///< modes repeat with this period (all from_s < repeat_s)
  std::optional<LinkFailures> link_failures;
  bool is_static() const noexcept { return modes.empty() && !link_failures; }
};

/// Everything of a scenario that makes the loop imperfect.
struct Imperfections {
  NetworkSpec network;
  SensingNoise noise;
  ClocksSpec clocks;
  GraphSchedule schedule;
  bool ideal() const noexcept { return network.ideal() && !noise.any() && clocks.ideal() && schedule.is_static(); }
};

}  // namespace cotrack
