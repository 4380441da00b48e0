#include "cotrack/analysis/convergence.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace cotrack {

double formation_size(std::span<const Offset> offsets) {
  double size = 0.0;
  for (std::size_t i = 0; i < offsets.size(); ++i)
    for (std::size_t j = i + 1; j < offsets.size(); ++j)
      size = std::max(size, std::hypot(offsets[i].px - offsets[j].px, offsets[i].py - offsets[j].py));
  return size > 0.0 ? size : 1.0;  // fewer than two distinct offsets: no size to scale by
}

namespace {
std::vector<Offset> offsets_of(const Scenario& s) {
  std::vector<Offset> out;
  out.reserve(s.robots.size());
  for (const RobotSpec& r : s.robots) out.push_back(r.offset);
  return out;
}
}  // namespace

double formation_size(const Scenario& s) { return formation_size(offsets_of(s)); }

double convergence_threshold(const ThresholdSpec& spec, std::span<const Offset> offsets) {
  return spec.relative ? *spec.relative * formation_size(offsets) : spec.absolute;
}

double convergence_threshold(const Scenario& s) {
  if (!s.analysis.threshold.relative) return s.analysis.threshold.absolute;  // no O(N²) pass for the default
  return convergence_threshold(s.analysis.threshold, offsets_of(s));
}

}  // namespace cotrack
