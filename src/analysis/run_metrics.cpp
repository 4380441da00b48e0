#include "cotrack/analysis/run_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace cotrack {

namespace {
double norm3(const FormationError& e) { return formation_error_norm(e); }
/// max(worst, n) where a NaN, once met, stays: a robot whose pose is not a number makes E not a
/// number (std::max would skip it and read the fleet as close).
void raise_to(double& worst, double n) {
  if (!std::isnan(worst) && !(n <= worst)) worst = n;
}
}  // namespace

double max_formation_error(std::span<const Pose> shifted_poses) {
  double worst = 0.0;
  for (std::size_t i = 1; i < shifted_poses.size(); ++i)
    raise_to(worst, norm3(formation_error(shifted_poses[i], shifted_poses[0])));
  return worst;
}

RunMetrics::RunMetrics(RunMetricsOptions options)
    : options_(options), holds_history_(!options.horizon_s || options.keep_history) {
  if (options_.horizon_s) {
    if (!std::isfinite(*options_.horizon_s) || *options_.horizon_s < 0)
      throw std::invalid_argument("RunMetrics: the horizon must be finite and non-negative");
    t_half_ = 0.5 * *options_.horizon_s;
  }
}

const std::vector<double>& RunMetrics::times() const {
  if (!holds_history_) throw std::logic_error("RunMetrics::times: no history is held (a horizon without keep_history)");
  return t_;
}

const std::vector<double>& RunMetrics::max_errors() const {
  if (!holds_history_)
    throw std::logic_error("RunMetrics::max_errors: no history is held (a horizon without keep_history)");
  return e_;
}

void RunMetrics::add(double t, std::span<const Pose> shifted_poses) {
  if (options_.horizon_s && t > *options_.horizon_s)
    throw std::logic_error("RunMetrics: a sample at t = " + std::to_string(t) + " s, after the horizon " +
                           std::to_string(*options_.horizon_s) + " s");
  last_.clear();
  double worst = 0.0;
  for (std::size_t i = 1; i < shifted_poses.size(); ++i) {
    const FormationError e = formation_error(shifted_poses[i], shifted_poses[0]);
    const double n = norm3(e);
    raise_to(worst, n);
    last_.push_back({static_cast<int>(i), e, n});
  }
  if (holds_history_) {
    t_.push_back(t);
    e_.push_back(worst);
  }
  // The running values, as the batch below computes them from the history: max_element's
  // comparison (the first of equal maxima; a NaN never replaces an earlier value), the
  // stretch broken by any sample not below the threshold (NaN included).
  if (count_ == 0 || peak_ < worst) peak_ = worst;
  if (worst < options_.settle_threshold) {
    if (!below_since_) below_since_ = t;
  } else {
    below_since_.reset();
  }
  ++count_;
  last_t_ = t, last_e_ = worst;
  if (options_.horizon_s && t >= t_half_ && worst > options_.noise_floor && std::isfinite(worst)) {
    const double y = std::log(worst);
    n_ += 1, st_ += t, sy_ += y, stt_ += t * t, sty_ += t * y;
  }
}

RunSummary RunMetrics::summary() const {
  RunSummary s;
  s.settling_threshold = options_.settle_threshold;
  s.num_samples = count_;
  if (count_ == 0) return s;
  s.t_final_s = last_t_;
  s.final_max_error = last_e_;
  s.final_errors = last_;
  auto fit = [&](double n, double st, double sy, double stt, double sty) {
    const double denom = n * stt - st * st;
    if (n >= 3 && denom > 0) s.decay_rate_per_s = -(n * sty - st * sy) / denom;
  };

  if (options_.horizon_s) {  // streamed
    s.peak_max_error = peak_;
    if (last_e_ < options_.settle_threshold) s.settling_time_s = below_since_;
    fit(n_, st_, sy_, stt_, sty_);
    return s;
  }

  // From the history, the window [t_m/2, t_m] known now.
  s.peak_max_error = *std::max_element(e_.begin(), e_.end());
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
  fit(n, st, sy, stt, sty);
  return s;
}

}  // namespace cotrack
