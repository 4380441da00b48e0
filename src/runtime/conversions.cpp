#include "cotrack/runtime/conversions.hpp"

#include <time.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace cotrack::runtime {
namespace {
constexpr double kTwoPi = 2.0 * kPi;
constexpr std::int64_t kNsPerS = 1'000'000'000;
}  // namespace

namespace wire {
namespace {
bool finite(double v) noexcept { return std::isfinite(v); }
bool finite(const Vector3& v) noexcept { return finite(v.x) && finite(v.y) && finite(v.z); }
bool finite(const std::array<double, 36>& a) noexcept {
  for (double v : a)
    if (!finite(v)) return false;
  return true;
}
}  // namespace

bool is_valid(const Time& m) noexcept { return m.nanosec < 1'000'000'000u; }
bool is_valid(const Header& m) noexcept { return is_valid(m.stamp); }
bool is_valid(const Twist& m) noexcept { return finite(m.linear) && finite(m.angular); }
bool is_valid(const TwistStamped& m) noexcept { return is_valid(m.header) && is_valid(m.twist); }
bool is_valid(const Odometry& m) noexcept {
  const Pose& p = m.pose.pose;
  return is_valid(m.header) && finite(p.position.x) && finite(p.position.y) && finite(p.position.z) &&
         finite(p.orientation.x) && finite(p.orientation.y) && finite(p.orientation.z) &&
         finite(p.orientation.w) && finite(m.pose.covariance) && is_valid(m.twist.twist) &&
         finite(m.twist.covariance);
}
bool is_valid(const PoseStamped& m) noexcept {
  const Pose& p = m.pose;
  return is_valid(m.header) && finite(p.position.x) && finite(p.position.y) && finite(p.position.z) &&
         finite(p.orientation.x) && finite(p.orientation.y) && finite(p.orientation.z) && finite(p.orientation.w);
}
bool is_valid(const TFMessage& m) noexcept {
  for (const TransformStamped& t : m.transforms) {
    const Quaternion& q = t.transform.rotation;
    if (!is_valid(t.header) || !finite(t.transform.translation) || !finite(q.x) || !finite(q.y) || !finite(q.z) ||
        !finite(q.w))
      return false;
  }
  return true;
}
bool is_valid(const Origin& m) noexcept {
  return is_valid(m.stamp) && (m.clock == Origin::kSystem || m.clock == Origin::kSim);
}
bool is_valid(const Clock& m) noexcept { return is_valid(m.clock); }
bool is_valid(const Broadcast& m) noexcept {
  return is_valid(m.header) && finite(m.x) && finite(m.y) && finite(m.theta);
}
bool is_valid(const Ready& m) noexcept { return is_valid(m.header) && is_valid(m.until); }
}  // namespace wire

double wrap_angle(double a) noexcept {
  double r = std::remainder(a, kTwoPi);  // [−π, π]
  if (r <= -kPi) r += kTwoPi;
  if (r > kPi) r = kPi;
  return r;
}

wire::Quaternion quaternion_from_yaw(double yaw) noexcept {
  const double h = 0.5 * yaw;
  return {0.0, 0.0, std::sin(h), std::cos(h)};
}

std::optional<double> yaw_from_quaternion(const wire::Quaternion& q) noexcept {
  const double n2 = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
  if (!std::isfinite(n2) || n2 < 1e-12) return std::nullopt;
  // The rotation's first column (R00, R10), both homogeneous of degree 2 in q.
  const double s = 2.0 * (q.w * q.z + q.x * q.y);
  const double c = q.w * q.w + q.x * q.x - q.y * q.y - q.z * q.z;
  if (s == 0.0 && c == 0.0) return std::nullopt;  // the x axis points along z: no yaw
  double yaw = std::atan2(s, c);
  if (yaw <= -kPi) yaw = kPi;
  return yaw;
}

double nearest_branch(double theta, double reference) noexcept {
  return theta + kTwoPi * std::floor((reference - theta) / kTwoPi + 0.5);
}

double HeadingUnwrapper::feed(double wrapped_yaw) noexcept {
  if (!started_) {
    started_ = true;
    turns_ = 0;
    if (reference_) turns_ = static_cast<std::int64_t>(std::floor((*reference_ - wrapped_yaw) / kTwoPi + 0.5));
  } else {
    const double d = wrapped_yaw - last_yaw_;
    if (d > kPi) --turns_;
    else if (d < -kPi) ++turns_;
  }
  last_yaw_ = wrapped_yaw;
  return wrapped_yaw + kTwoPi * static_cast<double>(turns_);
}

std::optional<double> HeadingUnwrapper::heading() const noexcept {
  if (!started_) return std::nullopt;
  return last_yaw_ + kTwoPi * static_cast<double>(turns_);
}

void HeadingUnwrapper::reset(std::optional<double> branch_reference) noexcept {
  reference_ = branch_reference;
  started_ = false;
  turns_ = 0;
}

std::int64_t nanoseconds_of(const wire::Time& t) noexcept {
  return static_cast<std::int64_t>(t.sec) * kNsPerS + static_cast<std::int64_t>(t.nanosec);
}

wire::Time time_from_nanoseconds(std::int64_t ns) {
  std::int64_t sec = ns / kNsPerS;
  std::int64_t rem = ns % kNsPerS;
  if (rem < 0) {
    rem += kNsPerS;
    --sec;
  }
  if (sec < std::numeric_limits<std::int32_t>::min() || sec > std::numeric_limits<std::int32_t>::max())
    throw std::out_of_range("time beyond the int32 seconds of builtin_interfaces/Time");
  return {static_cast<std::int32_t>(sec), static_cast<std::uint32_t>(rem)};
}

double seconds_of(const wire::Time& t) noexcept { return static_cast<double>(t.sec) + 1e-9 * t.nanosec; }

std::int64_t nanoseconds_from_seconds(double s) {
  if (!std::isfinite(s) || std::abs(s) > 9.2e9) throw std::out_of_range("time not representable in nanoseconds");
  const double whole = std::floor(s);
  return static_cast<std::int64_t>(whole) * kNsPerS + std::llround((s - whole) * 1e9);
}

wire::Time time_from_seconds(double s) { return time_from_nanoseconds(nanoseconds_from_seconds(s)); }

std::int64_t system_now_ns() noexcept {
  timespec ts{};
  ::clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

wire::Twist twist_of(const Velocity& u) noexcept { return {{u.v, 0.0, 0.0}, {0.0, 0.0, u.omega}}; }
Velocity velocity_of(const wire::Twist& t) noexcept { return {t.linear.x, t.angular.z}; }

wire::Pose pose_msg_of(const Pose& p) noexcept { return {{p.x, p.y, 0.0}, quaternion_from_yaw(p.theta)}; }

wire::Odometry odometry_of(const Pose& pose, const Velocity& u, const wire::Time& stamp,
                           std::string frame_id, std::string child_frame_id) {
  wire::Odometry m;
  m.header = {stamp, std::move(frame_id)};
  m.child_frame_id = std::move(child_frame_id);
  m.pose.pose = pose_msg_of(pose);
  m.twist.twist = twist_of(u);
  return m;
}

std::optional<PlanarOdometry> planar_of(const wire::Odometry& m) noexcept {
  const std::optional<double> yaw = yaw_from_quaternion(m.pose.pose.orientation);
  if (!yaw) return std::nullopt;
  return PlanarOdometry{nanoseconds_of(m.header.stamp), m.pose.pose.position.x, m.pose.pose.position.y, *yaw,
                        velocity_of(m.twist.twist)};
}

wire::Broadcast broadcast_msg(std::int32_t robot_id, std::int64_t k, const Pose& shifted_pose,
                              const wire::Time& sent) {
  wire::Broadcast b;
  b.header.stamp = sent;
  b.robot_id = robot_id;
  b.k = k;
  b.x = shifted_pose.x;
  b.y = shifted_pose.y;
  b.theta = shifted_pose.theta;
  return b;
}

}  // namespace cotrack::runtime
