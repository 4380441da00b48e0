#include "cotrack/sim/output_schedule.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "cotrack/sim/sampling_grid.hpp"

namespace cotrack {
namespace {

void require_positive(double step_s, double end_s, const char* what) {
  if (!(step_s > 0) || !(end_s > 0) || !std::isfinite(step_s) || !std::isfinite(end_s))
    throw std::invalid_argument(std::string("OutputSchedule::") + what + ": period and end must be positive and finite");
}

}  // namespace

OutputSchedule OutputSchedule::every(double output_period_s, double t_end_s) {
  require_positive(output_period_s, t_end_s, "every");
  return {Kind::every, output_period_s, t_end_s, static_cast<std::size_t>(count(output_period_s, t_end_s))};
}

OutputSchedule OutputSchedule::at_samples(double period_s, double t_final_s) {
  require_positive(period_s, t_final_s, "at_samples");
  return {Kind::at_samples, period_s, t_final_s, count_intervals(period_s, t_final_s) + 1};
}

OutputSchedule OutputSchedule::unclamped(double output_period_s, double t_end_s) {
  require_positive(output_period_s, t_end_s, "unclamped");
  // The number of j with j·Δ ≤ t_end + 1e-9 (the products increase with j): an estimate,
  // settled on the products time() computes.
  const double limit = t_end_s + 1e-9;
  auto n = static_cast<std::size_t>(std::floor(limit / output_period_s)) + 1;
  while (n > 1 && static_cast<double>(n - 1) * output_period_s > limit) --n;
  while (static_cast<double>(n) * output_period_s <= limit) ++n;
  return {Kind::unclamped, output_period_s, t_end_s, n};
}

OutputSchedule OutputSchedule::of(const Scenario& s, bool outputs_at_samples) {
  return outputs_at_samples ? at_samples(s.controller.period_s, s.simulation.t_final_s)
                            : every(s.simulation.output_period_s, s.simulation.t_final_s);
}

double OutputSchedule::time(std::size_t j) const noexcept {
  switch (kind_) {
    case Kind::every: return std::min(static_cast<double>(j) * step_s_, end_s_);
    case Kind::at_samples: return grid_time(j, size_ - 1, step_s_, end_s_);
    case Kind::unclamped: return static_cast<double>(j) * step_s_;
  }
  return end_s_;
}

}  // namespace cotrack
