#pragma once
// The quantiles the runtime's reports give (latch lag, sampling jitter, send delay, …): the
// one quantile of analysis/quantile.hpp, NaN for an empty sample (written as null in JSON).

#include "cotrack/analysis/quantile.hpp"

namespace cotrack::runtime {

using cotrack::quantile;

}  // namespace cotrack::runtime
