#pragma once
// The quantiles the runtime's reports give (latch lag, sampling jitter, send delay, …).

#include <vector>

namespace cotrack::runtime {

/// p-quantile (0 ≤ p ≤ 1) of a sample (0 if empty), by sorting a copy: linear between the
/// order statistics at p·(n − 1).
double quantile(std::vector<double> values, double p);

}  // namespace cotrack::runtime
