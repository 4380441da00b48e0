#pragma once
// A unicycle (mb-01) under constant inputs (v, ω) for a time τ, in closed form: the arc
//
//     θ(τ) = θ + ω τ,
//     x(τ) = x + v τ · sinc(ω τ / 2) · cos(θ + ω τ / 2),
//     y(τ) = y + v τ · sinc(ω τ / 2) · sin(θ + ω τ / 2),        sinc(u) = sin(u) / u,
//
// which is (v/ω)(sin(θ + ωτ) − sin θ) written without the division by ω, so it holds for
// ω = 0 (a straight line) and is accurate near it. A base that applies each velocity command
// until the next one moves exactly along these arcs (cotrack plant); a node advances its
// last odometry to t_k with the same function.

#include "cotrack/model/pose.hpp"

namespace cotrack {

/// sin(u)/u, with its Taylor series near 0 (|u| < 1e-4: error below 1e-20).
double sinc(double u) noexcept;

/// The pose after holding (v, ω) for `tau` seconds (tau may be negative: the arc backwards).
Pose advance_along_arc(const Pose& pose, const Velocity& u, double tau) noexcept;

}  // namespace cotrack
