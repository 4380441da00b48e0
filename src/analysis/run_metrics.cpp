#include "cotrack/analysis/run_metrics.hpp"

#include <algorithm>
#include <cmath>

namespace cotrack {

namespace {
double norm3(const FormationError& e) {
  return std::sqrt(e.ex * e.ex + e.ey * e.ey + e.etheta * e.etheta);
}
}  // namespace

double max_formation_error(std::span<const Pose> shifted_poses) {
  double worst = 0.0;
  for (std::size_t i = 1; i < shifted_poses.size(); ++i)
    worst = std::max(worst, norm3(formation_error(shifted_poses[i], shifted_poses[0])));
  return worst;
}

void RunMetrics::add(double t, std::span<const Pose> shifted_poses) {
  last_.clear();
  double worst = 0.0;
  for (std::size_t i = 1; i < shifted_poses.size(); ++i) {
    const FormationError e = formation_error(shifted_poses[i], shifted_poses[0]);
    const double n = norm3(e);
    worst = std::max(worst, n);
    last_.push_back({static_cast<int>(i), e, n});
  }
  t_.push_back(t);
  e_.push_back(worst);
}

RunSummary RunMetrics::summary() const {
  RunSummary s;
  s.settling_threshold = options_.settle_threshold;
  s.num_samples = t_.size();
  if (t_.empty()) return s;
  s.t_final_s = t_.back();
  s.final_max_error = e_.back();
  s.peak_max_error = *std::max_element(e_.begin(), e_.end());
  s.final_errors = last_;

  if (e_.back() < options_.settle_threshold) {
    std::size_t first = e_.size();  // first index of the final run below the threshold
    while (first > 0 && e_[first - 1] < options_.settle_threshold) --first;
    s.settling_time_s = t_[first];
  }

  // Least-squares slope of ln E over the second half, above the noise floor.
  const double t_half = 0.5 * t_.back();
  double n = 0, st = 0, sy = 0, stt = 0, sty = 0;
  for (std::size_t k = 0; k < t_.size(); ++k) {
    if (t_[k] < t_half || !(e_[k] > options_.noise_floor) || !std::isfinite(e_[k])) continue;
    const double y = std::log(e_[k]);
    n += 1, st += t_[k], sy += y, stt += t_[k] * t_[k], sty += t_[k] * y;
  }
  const double denom = n * stt - st * st;
  if (n >= 3 && denom > 0) s.decay_rate_per_s = -(n * sty - st * sy) / denom;
  return s;
}

}  // namespace cotrack
