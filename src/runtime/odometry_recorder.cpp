#include "cotrack/runtime/odometry_recorder.hpp"

#include <algorithm>
#include <cmath>

namespace cotrack::runtime {

bool OdometryTrack::add(double t, double x, double y, double wrapped_yaw, const Velocity& u) {
  if (t < -1e-9 || (!heard_.empty() && t <= heard_.back().t)) return false;
  heard_.push_back({t, {x, y, unwrap_.feed(wrapped_yaw)}, u});
  return true;
}

std::optional<HeardOdometry> OdometryTrack::at(double t) const {
  const auto& h = heard_;
  auto it = std::lower_bound(h.begin(), h.end(), t, [](const HeardOdometry& a, double x) { return a.t < x - 1e-6; });
  if (it == h.end()) return std::nullopt;
  if (std::abs(it->t - t) <= 1e-6) return *it;
  if (it == h.begin()) return std::nullopt;
  const HeardOdometry& a = *(it - 1);
  const HeardOdometry& b = *it;
  const double f = (t - a.t) / (b.t - a.t);
  auto mix = [f](double p, double q) { return p + f * (q - p); };
  return HeardOdometry{t, {mix(a.pose.x, b.pose.x), mix(a.pose.y, b.pose.y), mix(a.pose.theta, b.pose.theta)}, a.u};
}

OdometryRecorder::OdometryRecorder(const Participant& participant, const TopicNames& topics, int num_robots)
    : tracks_(static_cast<std::size_t>(num_robots + 1)) {
  readers_.emplace_back(participant, TopicNames::leader_odom(), QosProfile::subscribe_best_effort(2000));
  for (int i = 1; i <= num_robots; ++i)
    readers_.emplace_back(participant, topics.odom(i), QosProfile::subscribe_best_effort(2000));
}

void OdometryRecorder::take(std::int64_t origin_ns) {
  for (std::size_t r = 0; r < readers_.size(); ++r)
    for (const auto& m : readers_[r].take())
      if (const auto p = planar_of(m.message))
        tracks_[r].add(1e-9 * static_cast<double>(p->stamp_ns - origin_ns), p->x, p->y, p->yaw, p->velocity);
}

std::vector<int> OdometryRecorder::robots_unheard() const {
  std::vector<int> out;
  for (std::size_t r = 1; r < readers_.size(); ++r)
    if (readers_[r].matched_writers() < 1) out.push_back(static_cast<int>(r));
  return out;
}

void OdometryRecorder::attach_matched(WaitSet& waitset) const {
  for (std::size_t r = 1; r < readers_.size(); ++r) waitset.attach_matched(readers_[r]);
}

}  // namespace cotrack::runtime
