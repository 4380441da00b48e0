#include "cotrack/study/period_sweep.hpp"

#include "cotrack/analysis/spacing.hpp"

namespace cotrack {

std::vector<analysis::PeriodTrial> sweep_periods(
    const Scenario& s, double from_s, double to_s, int count,
    const std::function<void(std::size_t done, std::size_t total)>& progress) {
  const std::vector<double> periods = analysis::log_spaced(from_s, to_s, count);
  const analysis::ConvergenceCriterion criterion = analysis::ConvergenceCriterion::of(s);
  std::vector<analysis::PeriodTrial> trials;
  trials.reserve(periods.size());
  for (std::size_t k = 0; k < periods.size(); ++k) {
    trials.push_back(analysis::try_period(s, periods[k], criterion));
    if (progress) progress(k + 1, periods.size());
  }
  return trials;
}

}  // namespace cotrack
