#pragma once
// The p-quantile of a sample, the one rule of every report that gives one: `cotrack compare`'s
// medians over runs, the runtime's p50/p99 of latch lag, sampling jitter, send delay and
// odometry-to-command latency (runtime/quantile.hpp names this function).
//
// Linear between the order statistics at position p·(n − 1) of the sorted sample (the
// "type 7" rule of R and NumPy's default): for x_(0) ≤ … ≤ x_(n−1), pos = p·(n − 1),
// lo = ⌊pos⌋, hi = min(lo + 1, n − 1), Q = x_(lo) + (pos − lo)·(x_(hi) − x_(lo)).
//
// - An empty sample has no quantile: NaN, not a number that looks measured. JSON writes NaN
//   as null, so a reader of a report must take null as "no sample" (nlohmann's
//   j.value(key, 0.0) throws on null).
// - On an order statistic (pos an integer), or between equal ones, the value itself; between
//   an infinity and a number, that infinity; between −∞ and +∞, NaN. (The formula alone would
//   give NaN for 0·∞ and ∞ − ∞: `cotrack compare` takes medians of efforts and settling times
//   that may be infinite.)
// - NaN entries order after +∞ (a run that never settles ranks after every one that does):
//   a quantile that falls on or next to one is NaN.

#include <vector>

namespace cotrack {

/// The p-quantile (0 ≤ p ≤ 1) of `values` by the rule above; sorts its copy.
double quantile(std::vector<double> values, double p);

}  // namespace cotrack
