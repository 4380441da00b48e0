#pragma once
// Event-triggered broadcasting (the paper's future work; docs/trigger.md).
//
// A robot still samples, latches and commands at every t_k, but it puts its broadcast
// (θ_i, x̃_i) of (Tr-01) on the network only when it differs from what its receivers would
// predict from its last message m (sent at t_m) by more than a threshold that may decay:
//
//     ‖(θ_i(t_k), x̃_i(t_k)) − (θ̂_i, x̂_i)(t_k | m)‖₂ > c0 + c1 e^{−α t_k},             (T1)
//
// and always at its first sample. The prediction (θ̂, x̂) is
//
//   - `hold`:   the last message as it was, (θ_m, x̃_m);                                (T2)
//   - `leader`: the last message's shifted pose advanced from t_m to t_k along the leader's
//               motion (v0, ω0, known to every robot), then (Tr-01) of it — the
//               MotionPredictor of the delay compensation (robot_controller.hpp).       (T3)
//
// Receivers latch that same prediction: with `hold` the message they hold; with `leader`
// they advance it exactly as the sender did (the controller's `compensate`), so with no loss
// or delay the sender knows, bit for bit, what its receivers use. With c0 = c1 = 0 a robot
// sends whenever its broadcast changes at all, and its receivers latch the very same numbers
// as under periodic broadcasting: the run is the periodic one, bit for bit.
//
// Why a predictor: a formation on the move changes θ and x̃ all the time (x̃ = cos θ x +
// sin θ y turns with the robot), so under `hold` the difference grows at the formation's own
// speed and a small threshold is crossed at nearly every sample; `leader` predicts that motion
// and triggers only on the part of it the leader does not explain, the tracking error.

#include <cmath>

#include "cotrack/control/local_view.hpp"

namespace cotrack {

enum class TriggerRule { periodic, threshold };
enum class TriggerPredictor { hold, leader };

/// `controller.trigger`: periodic by default (every sample is broadcast).
struct TriggerSpec {
  TriggerRule rule = TriggerRule::periodic;
  double c0 = 0.0;     ///< ≥ 0, the threshold's floor (units of θ and x̃ together: rad, m)
  double c1 = 0.0;     ///< ≥ 0, its decaying part
  double alpha = 0.0;  ///< ≥ 0 (1/s), the decay rate
  TriggerPredictor predictor = TriggerPredictor::hold;

  bool periodic() const noexcept { return rule == TriggerRule::periodic; }
  /// The threshold of (T1) at t.
  double threshold_at(double t_s) const noexcept { return c0 + c1 * std::exp(-alpha * t_s); }
};

/// (T1): whether the broadcast `now` differs from the prediction by more than the threshold at t.
inline bool triggers(const TriggerSpec& spec, const RobotBroadcast& now, const RobotBroadcast& predicted,
                     double t_s) noexcept {
  return std::hypot(now.theta - predicted.theta, now.x_tilde - predicted.x_tilde) > spec.threshold_at(t_s);
}

}  // namespace cotrack
