#include "cotrack/runtime/plausibility.hpp"

#include <cmath>
#include <cstdlib>

namespace cotrack::runtime {

/// Rounding of a pose's computation (advance_along_arc, the shift by the offset).
constexpr double kRoundingM = 1e-6;

const char* plausibility_name(Plausibility p) noexcept {
  switch (p) {
    case Plausibility::ok: return "ok";
    case Plausibility::ahead: return "ahead";
    case Plausibility::jump: return "jump";
  }
  return "?";
}

PlausibilityLimits PlausibilityLimits::of(const Scenario& s) {
  PlausibilityLimits l;
  l.period_s = s.controller.period_s;
  l.stale_after_s = s.runtime.stale_after(s.controller.period_s);
  const SensingNoise& n = s.imperfections.noise;
  l.noise_margin_m = 2 * kNoiseSigmas * std::hypot(n.sigma_x, n.sigma_y);
  l.max_speed_m_s.assign(static_cast<std::size_t>(s.num_robots()) + 1, HUGE_VAL);  // the leader: no drive
  for (const RobotSpec& r : s.robots)
    if (r.drive) l.max_speed_m_s[static_cast<std::size_t>(r.id)] = r.drive->max_speed();
  return l;
}

bool PlausibilityLimits::jump_rule(int sender) const noexcept {
  return sender >= 0 && static_cast<std::size_t>(sender) < max_speed_m_s.size() &&
         std::isfinite(max_speed_m_s[static_cast<std::size_t>(sender)]);
}

Plausibility BroadcastPlausibility::check(int sender, std::int64_t k, const Pose& pose, double now_s) {
  // More than one period ahead of the receiver's clock (the header says why one is enough).
  if (static_cast<double>(k) * limits_.period_s > now_s + limits_.period_s * (1 + 1e-9)) return Plausibility::ahead;
  if (!limits_.jump_rule(sender)) return Plausibility::ok;
  const auto it = last_.find(sender);
  if (it != last_.end()) {
    const Last& l = it->second;
    const double dt_s = static_cast<double>(std::llabs(k - l.k)) * limits_.period_s;
    if (dt_s <= limits_.stale_after_s) {
      // Two periods more: each pose may be its sender's estimate (NodeCore's own_pose_at) from
      // odometry up to a period old, advanced along its last command (the header says why).
      const double allowed_m = limits_.max_speed_m_s[static_cast<std::size_t>(sender)] * (dt_s + 2 * limits_.period_s) +
                               limits_.noise_margin_m + kRoundingM;
      if (std::hypot(pose.x - l.x, pose.y - l.y) > allowed_m) return Plausibility::jump;
    }
    // The newest by k is the reference (a reordered older one changes nothing).
    if (k <= l.k) return Plausibility::ok;
  }
  last_[sender] = {k, pose.x, pose.y};
  return Plausibility::ok;
}

}  // namespace cotrack::runtime
