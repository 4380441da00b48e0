#pragma once
// What `cotrack launch` hears of the fleet: the odometry of the leader (rt/leader/odom, node 0)
// and of every robot's base (its binding's pose topic, rt/<prefix>I/odom by default), kept per
// node as a track of (t, world pose, twist) on the fleet's time since the origin, and read back
// at any output time. A robot's poses are made world poses as its node makes them
// (runtime/ros_bindings.hpp's PoseInput): the frame checked, REP 105 odometry through its
// origin — given, or fixed by the same rule from the same first odometry before t_0 — so
// trajectory.csv and the deviation from `cotrack run` are in the world frame.
//
// OdometryTrack is the pure part (no DDS): messages in stamp order, headings unwrapped from
// the first on, a message not newer than the last (or before t = 0) dropped; at(t) is the
// message stamped t (within 1 µs), or linear in (x, y, θ) between the two around it, with the
// twist of the earlier one — never extrapolated. OdometryRecorder holds one reader and one
// track per node.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "cotrack/model/pose.hpp"
#include "cotrack/runtime/conversions.hpp"
#include "cotrack/runtime/dds.hpp"
#include "cotrack/runtime/domain.hpp"
#include "cotrack/runtime/ros_bindings.hpp"

namespace cotrack::runtime {

struct HeardOdometry {
  double t = 0.0;  ///< seconds since the origin
  Pose pose;       ///< world pose, heading unwrapped
  Velocity u;      ///< body twist (v, ω)
};

class OdometryTrack {
 public:
  /// A message stamped t_s (seconds since the origin) with a wrapped yaw; false if dropped.
  bool add(double t_s, double x, double y, double wrapped_yaw, const Velocity& u);
  /// The pose heard at t (see above), nothing outside the messages' span.
  std::optional<HeardOdometry> at(double t) const;
  const std::vector<HeardOdometry>& heard() const noexcept { return heard_; }

 private:
  std::vector<HeardOdometry> heard_;
  HeadingUnwrapper unwrap_;
};

class OdometryRecorder {
 public:
  /// Readers for the leader's odometry and every robot's pose as bound (best effort, deep
  /// enough for the messages between two takes); `scenario`: the robots' initial poses.
  OdometryRecorder(const Participant& participant, const RosBindings& bindings, const Scenario& scenario);

  /// Takes every message waiting into the tracks, stamps relative to `origin_ns`.
  void take(std::int64_t origin_ns);
  /// Robots (1..N) whose odometry no writer offers yet as DDS discovery knows it: a reader
  /// drops what a writer it has not matched sends.
  std::vector<int> robots_unheard() const;
  /// Wakes `waitset` when a robot's odometry reader matches a writer.
  void attach_matched(WaitSet& waitset) const;
  /// Node r's track (0: the leader).
  const OdometryTrack& track(std::size_t r) const { return tracks_.at(r); }
  const std::vector<OdometryTrack>& tracks() const noexcept { return tracks_; }
  /// The readers' DDS handles (for runtime/ros_graph.hpp).
  std::vector<dds_entity_t> handles() const {
    std::vector<dds_entity_t> out;
    for (const auto& r : readers_) out.push_back(r.handle());
    return out;
  }
  /// Robot i's (1..N) odometry origin in the world once known (what a restarted node is given).
  const std::optional<Pose>& odom_origin(int robot) const { return inputs_.at(static_cast<std::size_t>(robot - 1)).origin(); }
  /// Robot i's messages refused for their frame.
  std::uint64_t wrong_frames(int robot) const { return inputs_.at(static_cast<std::size_t>(robot - 1)).wrong_frames(); }

 private:
  std::vector<PoseReader> readers_;  // [0]: the leader's odometry (world frame)
  std::vector<PoseInput> inputs_;    // robots 1..N
  std::vector<OdometryTrack> tracks_;
};

}  // namespace cotrack::runtime
