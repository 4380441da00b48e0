#pragma once
// The robots as bodies: how close they come to each other, and how long they are outside an
// arena. Reports only: the law has no avoidance, nothing here changes a run.
//
// Over plain data: output times t_j and the robots' world positions there (index 0, the
// virtual leader, has no body and is ignored). Between two outputs each robot is taken to move
// on the straight segment from its position at t_j to its position at t_{j+1}, at constant
// speed — exact for straight-line motion at constant speed, and off by O(Δt²·v²·κ) on a
// path of curvature κ.
//
// Distances. Robots i and j (i < j) have the relative position d(s) = d_a + s (d_b − d_a),
// s = (t − t_j)/(t_{j+1} − t_j) ∈ [0, 1], so ‖d(s)‖² = ‖d_a‖² + 2s d_a·Δ + s²‖Δ‖², Δ = d_b − d_a,
// is a quadratic in s: its minimum on [0, 1] is at s* = clamp(−d_a·Δ/‖Δ‖², 0, 1), and it is
// below (2ρ)² exactly on the open interval between its two roots. With a safety radius ρ
// (each robot a disc of radius ρ) a *close approach* of a pair is a maximal time interval on
// which their distance is below 2ρ: the discs overlap.
//
// Arena [x_min, x_max] × [y_min, y_max]. On one segment a robot is inside for the s with
// x_min ≤ x(s) ≤ x_max and y_min ≤ y(s) ≤ y_max, an interval (a clip of the segment, as in
// Liang–Barsky); the rest of the segment's duration is time outside.

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "cotrack/model/pose.hpp"
#include "cotrack/sim/scenario.hpp"

namespace cotrack {

/// One close approach of robots i < j: the distance below 2ρ from `from_s` on.
struct CloseApproach {
  int i = 0, j = 0;
  double from_s = 0.0;
  std::optional<double> to_s;     ///< when the distance is back at 2ρ; none: still close at the end
  double min_distance_m = 0.0;    ///< the closest they come in it
  double min_at_s = 0.0;
};

struct BodiesSummary {
  /// The minimum pairwise distance over the run (with at least two robots), when and who.
  std::optional<double> min_distance_m;
  double min_distance_at_s = 0.0;
  int min_pair_i = 0, min_pair_j = 0;
  std::optional<double> safety_radius_m;
  std::vector<CloseApproach> approaches;  ///< in order of their start (then pair)
  std::vector<double> time_outside_s;     ///< robot i at i − 1 (with an arena; else empty)
  std::optional<ArenaSpec> arena;
};

class BodyMetrics {
 public:
  BodyMetrics(const BodiesSpec& spec, int num_robots);

  /// One output time and the world poses there, leader first.
  void add(double t, std::span<const Pose> world_poses);
  BodiesSummary summary() const;

 private:
  struct PairState {
    bool close = false;
    std::size_t open = 0;  // index in approaches_ of its open approach, when close
  };
  void pair_segment(std::size_t i, std::size_t j, double ta, double tb, const Pose* a, const Pose* b);
  void outside_segment(std::size_t i, double ta, double tb, const Pose& a, const Pose& b);
  void record_distance(std::size_t i, std::size_t j, double d, double t);

  BodiesSpec spec_;
  std::size_t n_;
  std::optional<double> t_prev_;
  std::vector<Pose> prev_;            // robots 1..N at 0..N−1
  std::vector<PairState> pairs_;      // i < j, row-major upper triangle
  BodiesSummary out_;
};

}  // namespace cotrack
