#pragma once
// Whether a received broadcast could be its sender's, beside the controller's index-gap rule
// (control/robot_controller.cpp: |k − k_latched| ≤ max_index_gap). Two rules, each counted
// apart by NodeCore (NodeStats::refused_ahead, refused_jump; docs/security.md, "Plausibility"):
//
//   ahead  its sample instant k·T0 is more than one period ahead of the receiver's clock:
//          k·T0 > now + T0. No sender's broadcast of sample k goes out before t_k − T0/2 (the
//          leader's go T0/2 early, and so does every node's sample 0 on the system clock), and
//          the fleet shares one clock (system time, or /clock), so a legitimate one is always
//          within; a forged index far ahead would otherwise be held until the receiver gets
//          there and then latched. `now` is the fleet's clock as far as the receiver knows it
//          may be: under lockstep sim time the later of the last clock message it took and
//          the `until` it last answered (NodeCore::clock_may_reach), since a peer that heard the
//          clock first may broadcast before the receiver's own clock message arrives.
//
//   jump   its position is farther from the same sender's last accepted one than the sender
//          could have driven in between plus what sensing noise can add:
//
//              |p_k − p_k'| > V · (|k − k'| + 2) · T0 + 2 · kNoiseSigmas · hypot(σ_x, σ_y) + 1 µm
//
//          V = the sender's drive's fastest straight motion r·m (model/drive.hpp: no command
//          its wheels give is faster, clip or keep-curvature); the arc between two poses is
//          never shorter than the chord. The two periods more: a node broadcasts its pose at
//          t_k as its newest odometry advanced to t_k along its last command (NodeCore's
//          own_pose_at; on the system clock the odometry of t_k − 5 ms), which is off the truth
//          by at most V times the advance if the base had not applied that command yet — up
//          to a period for each of the two poses (odometry older than T0 is the odometry's
//          timeout coming). σ: the scenario's sensing noise (imperfections), once
//          on each of the two poses; kNoiseSigmas = 7: a pose's noise exceeds 7·hypot(σ_x, σ_y)
//          only if one axis exceeds 7σ, probability at most 2·2.6·10⁻¹², so a 20-robot fleet
//          at 25 Hz broadcasting for a year (1.6·10¹⁰ poses) expects 0.08 such poses — and
//          each would only be refused (the sender's older pose held), never acted on.
//          1 µm absorbs the rounding of the pose's computation.
//
//          Without a drive there is no V: the law (cont-000) bounds no speed a priori,
//          v_i = v0 − kv·Σ_j a_ij (x̃_i − x̃_j) with x̃ = x cos θ + y sin θ, whose differences grow
//          with the distance from the world's origin times the heading differences
//          (kv·|p|·|θ_i − θ_j|), so no bound from v0 and the gains alone holds: the jump rule
//          is then off (the report says so: jump_rule false), and the ahead rule still applies.
//          The leader (sender 0) has no drive either.
//
//          A sender whose last accepted broadcast is older than runtime.stale_after (by their
//          sample indices) starts afresh: its held message is out of the sums by then anyway,
//          and a sender refused for that long (e.g. because a forged pose was accepted first)
//          is heard again instead of being refused until V·Δt covers the forgery.

#include <cstdint>
#include <map>
#include <vector>

#include "cotrack/model/pose.hpp"
#include "cotrack/sim/scenario.hpp"

namespace cotrack::runtime {

inline constexpr double kNoiseSigmas = 7.0;

enum class Plausibility { ok, ahead, jump };
const char* plausibility_name(Plausibility p) noexcept;

struct PlausibilityLimits {
  double period_s = 0.04;
  double stale_after_s = 0.12;
  double noise_margin_m = 0.0;  ///< 2·kNoiseSigmas·hypot(σ_x, σ_y)
  /// Per sender 0..N (0 the leader): its fastest speed, m/s; infinity: no jump rule for it.
  std::vector<double> max_speed_m_s;

  static PlausibilityLimits of(const Scenario& s);
  bool jump_rule(int sender) const noexcept;
};

class BroadcastPlausibility {
 public:
  explicit BroadcastPlausibility(PlausibilityLimits limits) : limits_(std::move(limits)) {}

  /// Sender j's broadcast of sample k at shifted position `pose`, received at `now_s` on the
  /// fleet's clock. An `ok` one becomes the sender's reference for the next.
  Plausibility check(int sender, std::int64_t k, const Pose& pose, double now_s);
  const PlausibilityLimits& limits() const noexcept { return limits_; }

 private:
  struct Last {
    std::int64_t k;
    double x, y;
  };
  PlausibilityLimits limits_;
  std::map<int, Last> last_;
};

}  // namespace cotrack::runtime
