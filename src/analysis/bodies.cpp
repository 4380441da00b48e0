#include "cotrack/analysis/bodies.hpp"

#include <algorithm>
#include <cmath>

namespace cotrack {

BodyMetrics::BodyMetrics(const BodiesSpec& spec, int num_robots)
    : spec_(spec), n_(static_cast<std::size_t>(std::max(num_robots, 0))) {
  pairs_.resize(n_ * (n_ - (n_ > 0 ? 1 : 0)) / 2);
  out_.safety_radius_m = spec.safety_radius_m;
  out_.arena = spec.arena;
  if (spec.arena) out_.time_outside_s.assign(n_, 0.0);
}

void BodyMetrics::record_distance(std::size_t i, std::size_t j, double d, double t) {
  if (!out_.min_distance_m || d < *out_.min_distance_m) {
    out_.min_distance_m = d;
    out_.min_distance_at_s = t;
    out_.min_pair_i = static_cast<int>(i + 1), out_.min_pair_j = static_cast<int>(j + 1);
  }
}

void BodyMetrics::add(double t, std::span<const Pose> world) {
  if (world.size() < n_ + 1) return;
  const Pose* now = world.data() + 1;  // robots; the leader has no body
  if (!t_prev_) {
    std::size_t p = 0;
    for (std::size_t i = 0; i < n_; ++i)
      for (std::size_t j = i + 1; j < n_; ++j, ++p) {
        const double d = std::hypot(now[j].x - now[i].x, now[j].y - now[i].y);
        record_distance(i, j, d, t);
        if (spec_.safety_radius_m && d < 2 * *spec_.safety_radius_m) {
          pairs_[p] = {true, out_.approaches.size()};
          out_.approaches.push_back({static_cast<int>(i + 1), static_cast<int>(j + 1), t, std::nullopt, d, t});
        }
      }
  } else if (t > *t_prev_) {
    for (std::size_t i = 0; i < n_; ++i)
      for (std::size_t j = i + 1; j < n_; ++j) pair_segment(i, j, *t_prev_, t, prev_.data(), now);
    if (spec_.arena)
      for (std::size_t i = 0; i < n_; ++i) outside_segment(i, *t_prev_, t, prev_[i], now[i]);
  }
  t_prev_ = t;
  prev_.assign(now, now + n_);
}

void BodyMetrics::pair_segment(std::size_t i, std::size_t j, double ta, double tb, const Pose* a, const Pose* b) {
  const double dt = tb - ta;
  const double dax = a[j].x - a[i].x, day = a[j].y - a[i].y;  // d_a
  const double ddx = (b[j].x - b[i].x) - dax, ddy = (b[j].y - b[i].y) - day;  // Δ = d_b − d_a
  const double qa = ddx * ddx + ddy * ddy;        // ‖Δ‖²
  const double half_qb = dax * ddx + day * ddy;   // d_a·Δ
  const double qc = dax * dax + day * day;        // ‖d_a‖²
  const double s_min = qa > 0 ? std::clamp(-half_qb / qa, 0.0, 1.0) : 0.0;
  const double d_min = std::sqrt(std::max(0.0, qc + s_min * (2 * half_qb + s_min * qa)));
  record_distance(i, j, d_min, ta + s_min * dt);
  if (!spec_.safety_radius_m) return;

  // The s in [0, 1] with ‖d(s)‖ < 2ρ: the open interval between the roots, clipped.
  const double r2 = 4 * *spec_.safety_radius_m * *spec_.safety_radius_m;
  double lo = 1.0, hi = 0.0;  // empty
  if (qa > 0) {
    const double disc = half_qb * half_qb - qa * (qc - r2);
    if (disc > 0) {
      const double root = std::sqrt(disc);
      lo = std::max(0.0, (-half_qb - root) / qa);
      hi = std::min(1.0, (-half_qb + root) / qa);
    }
  } else if (qc < r2) {
    lo = 0.0, hi = 1.0;
  }
  const std::size_t p = i * n_ - i * (i + 1) / 2 + (j - i - 1);
  PairState& st = pairs_[p];
  const bool below = lo < hi;
  if (!st.close && below) {  // a new approach starts in this segment
    st = {true, out_.approaches.size()};
    out_.approaches.push_back({static_cast<int>(i + 1), static_cast<int>(j + 1), ta + lo * dt, std::nullopt, d_min,
                               ta + s_min * dt});
  }
  if (!st.close) return;
  CloseApproach& c = out_.approaches[st.open];
  if (below && d_min < c.min_distance_m) c.min_distance_m = d_min, c.min_at_s = ta + s_min * dt;
  if (!below) {  // close at the segment's start only by rounding: it ends there
    c.to_s = ta;
    st.close = false;
  } else if (hi < 1.0) {
    c.to_s = ta + hi * dt;
    st.close = false;
  }
}

void BodyMetrics::outside_segment(std::size_t i, double ta, double tb, const Pose& a, const Pose& b) {
  const ArenaSpec& box = *spec_.arena;
  double lo = 0.0, hi = 1.0;  // the part of the segment inside, clipped axis by axis
  const auto clip = [&](double from, double delta, double min, double max) {
    if (delta == 0.0) {
      if (from < min || from > max) lo = 1.0, hi = 0.0;
      return;
    }
    double s0 = (min - from) / delta, s1 = (max - from) / delta;
    if (s0 > s1) std::swap(s0, s1);
    lo = std::max(lo, s0), hi = std::min(hi, s1);
  };
  clip(a.x, b.x - a.x, box.x_min, box.x_max);
  clip(a.y, b.y - a.y, box.y_min, box.y_max);
  out_.time_outside_s[i] += (tb - ta) * (1.0 - std::max(0.0, hi - lo));
}

BodiesSummary BodyMetrics::summary() const {
  BodiesSummary s = out_;
  std::stable_sort(s.approaches.begin(), s.approaches.end(),
                   [](const CloseApproach& x, const CloseApproach& y) { return x.from_s < y.from_s; });
  return s;
}

}  // namespace cotrack
