#pragma once
// Logarithmically spaced values, the grid of every period scan and geometric sweep
// (`cotrack analyze --sweep-period`, `cotrack sweep --param KEY=A:B:N:log`).
//
// Value k of N is a·(b/a)^(k/(N−1)), except the last, which is b itself: the grid ends on the
// number the user wrote, not on a·(b/a), which can differ from b in the last bit.

#include <vector>

namespace cotrack::analysis {

/// N values spaced logarithmically in [a, b] (a, b > 0, N ≥ 1; N = 1 gives a). Throws
/// std::invalid_argument otherwise.
std::vector<double> log_spaced(double a, double b, int n);

}  // namespace cotrack::analysis
