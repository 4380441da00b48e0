#pragma once
// Between the wire's messages (wire.hpp) and cotrack's poses, velocities and times.
//
// - Headings: a planar heading θ travels as the quaternion (0, 0, sin θ/2, cos θ/2); read back
//   it is the yaw wrapped to (−π, π]. The law needs the real heading, so a receiver unwraps the
//   sequence of yaws it hears (HeadingUnwrapper). The broadcast carries θ as a plain double and
//   needs no unwrapping.
// - Times: (sec, nanosec) ↔ integer nanoseconds ↔ seconds. Arithmetic on absolute times is
//   done in nanoseconds (system time since the epoch does not fit a double to the nanosecond).
// - Odometry: pose in the world (header.frame_id) and the body-frame twist: linear.x = v,
//   angular.z = ω (child_frame_id), covariances zero (unknown).

#include <cstdint>
#include <optional>
#include <string>

#include "cotrack/model/pose.hpp"
#include "cotrack/runtime/wire.hpp"

namespace cotrack::runtime {

inline constexpr double kPi = 3.14159265358979323846;

/// a wrapped to (−π, π].
double wrap_angle(double a) noexcept;

/// The rotation by yaw about z.
wire::Quaternion quaternion_from_yaw(double yaw) noexcept;

/// The yaw of a rotation about z (atan2 of the rotation's first column, which does not depend
/// on the quaternion's norm), in (−π, π]. nullopt for a non-finite or (near-)zero quaternion.
std::optional<double> yaw_from_quaternion(const wire::Quaternion& q) noexcept;

/// Turns wrapped yaws (−π, π] into the real, continuous heading: between two consecutive
/// yaws the heading is assumed to turn by less than π (at 100 Hz odometry: ω < 314 rad/s).
/// The first yaw picks the branch: as is, or the branch θ + 2πn nearest a reference heading
/// (e.g. the leader's: runtime.initial_branch = nearest-leader). The result is the wrapped
/// yaw plus a whole number of turns, so it never drifts however long it runs.
class HeadingUnwrapper {
 public:
  /// The first yaw is taken as is.
  HeadingUnwrapper() = default;
  /// The first yaw is put on the branch nearest `branch_reference`.
  explicit HeadingUnwrapper(double branch_reference) : reference_(branch_reference) {}

  /// The real heading of this wrapped yaw.
  double feed(double wrapped_yaw) noexcept;
  /// The last heading fed, if any.
  std::optional<double> heading() const noexcept;
  /// Forgets the history; the next yaw picks the branch again (nullopt: as is).
  void reset(std::optional<double> branch_reference = std::nullopt) noexcept;
  /// Whole turns added to the yaws so far (heading = yaw + 2π·turns).
  std::int64_t turns() const noexcept { return turns_; }

 private:
  std::optional<double> reference_;
  bool started_ = false;
  double last_yaw_ = 0.0;
  std::int64_t turns_ = 0;
};

/// The θ + 2πn nearest `reference` (ties: the larger).
double nearest_branch(double theta, double reference) noexcept;

// ---- time ---------------------------------------------------------------------------------

std::int64_t nanoseconds_of(const wire::Time& t) noexcept;
/// std::out_of_range if the seconds do not fit an int32.
wire::Time time_from_nanoseconds(std::int64_t ns);
double seconds_of(const wire::Time& t) noexcept;
/// Rounded to the nearest nanosecond; std::out_of_range outside int32 seconds or non-finite.
wire::Time time_from_seconds(double s);
/// Rounded to the nearest nanosecond (std::out_of_range if non-finite or beyond ±292 years).
std::int64_t nanoseconds_from_seconds(double s);

/// The system clock (CLOCK_REALTIME), nanoseconds since the epoch: ROS 2's wall time.
std::int64_t system_now_ns() noexcept;

// ---- velocities and poses -----------------------------------------------------------------

wire::Twist twist_of(const Velocity& u) noexcept;
/// (linear.x, angular.z): the unicycle's part of a twist.
Velocity velocity_of(const wire::Twist& t) noexcept;

/// The planar pose (x, y, θ) as a 3-D pose: z = 0, a rotation by θ about z.
wire::Pose pose_msg_of(const Pose& p) noexcept;

/// A planar odometry reading: the pose with its yaw wrapped to (−π, π], and the body twist.
struct PlanarOdometry {
  std::int64_t stamp_ns = 0;
  double x = 0.0, y = 0.0;
  double yaw = 0.0;        ///< wrapped; feed it to a HeadingUnwrapper
  Velocity velocity;       ///< (twist.linear.x, twist.angular.z)
};

/// nav_msgs/Odometry of a planar pose and body velocity at `stamp`.
wire::Odometry odometry_of(const Pose& pose, const Velocity& u, const wire::Time& stamp,
                           std::string frame_id, std::string child_frame_id);
/// nullopt if the orientation is degenerate (zero quaternion).
std::optional<PlanarOdometry> planar_of(const wire::Odometry& m) noexcept;

/// A Broadcast of robot `robot_id` at sample k with its shifted pose, sent at `sent`.
wire::Broadcast broadcast_msg(std::int32_t robot_id, std::int64_t k, const Pose& shifted_pose,
                              const wire::Time& sent);
/// The shifted pose a Broadcast carries.
inline Pose pose_of(const wire::Broadcast& b) noexcept { return {b.x, b.y, b.theta}; }

}  // namespace cotrack::runtime
