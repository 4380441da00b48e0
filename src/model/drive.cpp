#include "cotrack/model/drive.hpp"

#include <algorithm>
#include <cmath>

namespace cotrack {

const char* saturation_name(Saturation s) noexcept {
  return s == Saturation::clip ? "clip" : "keep-curvature";
}

WheelSpeeds wheel_speeds(const DriveSpec& d, const Velocity& c) noexcept {
  // (D1)
  const double turn = c.omega * d.axle_length_m;
  const double two_r = 2 * d.wheel_radius_m;
  return {(2 * c.v + turn) / two_r, (2 * c.v - turn) / two_r};
}

Velocity body_velocity(const DriveSpec& d, const WheelSpeeds& w) noexcept {
  // (D2)
  return {d.wheel_radius_m * (w.right + w.left) / 2, d.wheel_radius_m * (w.right - w.left) / d.axle_length_m};
}

double requested_wheel_speed(const DriveSpec& d, const Velocity& c) noexcept {
  // (D3)
  return (2 * std::abs(c.v) + std::abs(c.omega) * d.axle_length_m) / (2 * d.wheel_radius_m);
}

DriveResponse apply_drive(const DriveSpec& d, const Velocity& c) noexcept {
  const double m = d.max_wheel_speed_rad_s;
  DriveResponse r;
  r.requested = requested_wheel_speed(d, c);
  if (!(r.requested > m)) {  // within the diamond (or not a number): applied as it is
    r.applied = c;
    return r;
  }
  r.saturated = true;
  if (d.saturation == Saturation::keep_curvature) {
    const double s = m / r.requested;  // the faster wheel lands on m
    r.applied = {s * c.v, s * c.omega};
    return r;
  }
  const WheelSpeeds w = wheel_speeds(d, c);
  r.applied = body_velocity(d, {std::clamp(w.right, -m, m), std::clamp(w.left, -m, m)});
  return r;
}

namespace {

// Robotarium (GRITS, Georgia Tech): the GRITSbot's wheel radius 0.016 m and wheel speed limit
// 12.5 rad/s (0.2 m/s straight) of the Robotarium simulator, axle 0.11 m as issue 10 gives it.
// TurtleBot3 Burger (ROBOTIS e-manual, Specifications and the robot's description): wheel
// radius 0.033 m, wheel separation 0.160 m, maximum translational velocity 0.22 m/s; the wheel
// limit is what that speed implies, 0.22 / 0.033 = 6.67 rad/s. docs/drive.md says more.
DriveSpec robotarium() { return {0.016, 0.11, 12.5, Saturation::clip, "robotarium"}; }
DriveSpec turtlebot3_burger() { return {0.033, 0.160, 0.22 / 0.033, Saturation::clip, "turtlebot3-burger"}; }

}  // namespace

const std::vector<std::string>& drive_preset_names() {
  static const std::vector<std::string> names = {"robotarium", "turtlebot3-burger"};
  return names;
}

std::optional<DriveSpec> drive_preset(std::string_view name) {
  if (name == "robotarium") return robotarium();
  if (name == "turtlebot3-burger") return turtlebot3_burger();
  return std::nullopt;
}

}  // namespace cotrack
