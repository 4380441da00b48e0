#pragma once
// Differential-drive bases: the unicycle command (v, ω) of (mb-01) as two wheel speeds, and
// what a base with bounded wheels really applies.
//
// A base with wheel radius r and axle length L (the distance between the wheels' contact
// points) turns its right and left wheels at
//
//     ω_R = (2v + ω·L) / (2r),        ω_L = (2v − ω·L) / (2r),                        (D1)
//
// and, back from the wheels,
//
//     v = r (ω_R + ω_L) / 2,          ω = r (ω_R − ω_L) / L.                          (D2)
//
// Each wheel turns at most m rad/s either way. Since max(|a + b|, |a − b|) = |a| + |b|, the
// larger wheel speed a command asks for is
//
//     w(v, ω) = max(|ω_R|, |ω_L|) = (2|v| + |ω|·L) / (2r),                              (D3)
//
// so the commands a base can give exactly are the diamond |v|/(r m) + |ω| L/(2 r m) ≤ 1:
// straight at most v_max = r·m, turning in place at most ω_max = 2 r m / L.
//
// A command outside it is saturated in one of two ways:
//
//   - clip: each wheel is clipped on its own, ω'_R,L = clamp(ω_R,L, −m, m), and the applied
//     command is (D2) of the clipped wheels (the Robotarium's rule). A command that asks too
//     much of one wheel only then turns less (or more) than asked: the path bends.
//   - keep-curvature: both wheels are scaled by one factor s = m / w(v, ω) < 1, so the faster
//     one is at the limit: (v', ω') = s·(v, ω). The path's curvature κ = ω/v is kept; the base
//     only goes slower along it.
//
// A command with w(v, ω) ≤ m is applied as it is (not through (D1)–(D2), which would round):
// a drive whose limit is never reached changes no bit of a run.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cotrack/model/pose.hpp"

namespace cotrack {

enum class Saturation { clip, keep_curvature };

/// "clip" | "keep-curvature".
const char* saturation_name(Saturation s) noexcept;

/// A differential-drive base: wheel radius r, axle length L, wheel speed limit m.
struct DriveSpec {
  double wheel_radius_m = 0.0;            ///< r > 0
  double axle_length_m = 0.0;             ///< L > 0
  double max_wheel_speed_rad_s = 0.0;     ///< m > 0, either direction
  Saturation saturation = Saturation::clip;
  std::string preset;                     ///< the preset's name, if it is one; empty otherwise

  /// The fastest straight motion, r·m.
  double max_speed() const noexcept { return wheel_radius_m * max_wheel_speed_rad_s; }
  /// The fastest turn in place, 2 r m / L.
  double max_turn_rate() const noexcept { return 2 * wheel_radius_m * max_wheel_speed_rad_s / axle_length_m; }
};

struct WheelSpeeds {
  double right = 0.0;  ///< ω_R, rad/s
  double left = 0.0;   ///< ω_L, rad/s
};

/// (D1): the wheel speeds of a command.
WheelSpeeds wheel_speeds(const DriveSpec& drive, const Velocity& command) noexcept;

/// (D2): the command of two wheel speeds.
Velocity body_velocity(const DriveSpec& drive, const WheelSpeeds& wheels) noexcept;

/// (D3): the larger wheel speed the command asks for, (2|v| + |ω| L) / (2r).
double requested_wheel_speed(const DriveSpec& drive, const Velocity& command) noexcept;

/// What a base does with one command.
struct DriveResponse {
  Velocity applied;             ///< the command as the base gives it
  double requested = 0.0;       ///< (D3) of the command asked for
  bool saturated = false;       ///< requested > m: `applied` differs from the command
};

/// The command as the base applies it (clip or keep-curvature, see above); the command
/// itself, bit for bit, when no wheel exceeds its limit.
DriveResponse apply_drive(const DriveSpec& drive, const Velocity& command) noexcept;

/// The built-in bases (docs/drive.md gives their sources): "robotarium",
/// "turtlebot3-burger". Both saturate by `clip`.
std::optional<DriveSpec> drive_preset(std::string_view name);
const std::vector<std::string>& drive_preset_names();

}  // namespace cotrack
