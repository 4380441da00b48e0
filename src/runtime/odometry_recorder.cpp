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

OdometryRecorder::OdometryRecorder(const Participant& participant, const RosBindings& bindings, const Scenario& s)
    : tracks_(s.robots.size() + 1) {
  // Reliable and transient-local, as the leader publishes it: under sim time the leader waits
  // at t_0 for this reader to acknowledge its odometry (runtime/leader_process.hpp), since a
  // reader drops what a writer it has not matched yet sends and only an acknowledgement tells
  // the writer; matched after the write, it still receives it from the leader's history.
  QosProfile leader = QosProfile::leader_odometry();
  leader.depth = 2000;
  readers_.emplace_back(participant, TopicNames::leader_odom(), PoseSource::world, leader);
  for (const RosBinding& b : bindings.robots) {
    readers_.emplace_back(participant, b, 2000);
    inputs_.emplace_back(b, s.robots.at(static_cast<std::size_t>(b.robot - 1)).initial_pose);
  }
}

void OdometryRecorder::take(std::int64_t origin_ns) {
  for (std::size_t r = 0; r < readers_.size(); ++r)
    for (const HeardPose& m : readers_[r].take()) {
      const double t = 1e-9 * static_cast<double>(m.stamp_ns - origin_ns);
      Pose world = m.pose;
      if (r > 0) {
        const PoseInput::Result in = inputs_[r - 1].take(m.frame, m.pose, t);
        if (in.verdict != PoseInput::Verdict::used) continue;
        world = in.world;
      }
      tracks_[r].add(t, world.x, world.y, world.theta, m.u.value_or(Velocity{}));
    }
}

std::vector<int> OdometryRecorder::robots_unheard() const {
  std::vector<int> out;
  for (std::size_t r = 1; r < readers_.size(); ++r)
    if (readers_[r].matched_writers() < 1) out.push_back(static_cast<int>(r));
  return out;
}

void OdometryRecorder::attach_matched(WaitSet& waitset) const {
  for (std::size_t r = 1; r < readers_.size(); ++r) readers_[r].attach_matched_to(waitset);
}

}  // namespace cotrack::runtime
