#pragma once
// Positions from the trajectory.csv of `cotrack run` or `cotrack launch` (t,robot,x,y,…), and
// how far two runs are apart in them.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "support/text_files.hpp"

namespace cotrack::testing {

/// (t in µs, node) → (x, y).
using Positions = std::map<std::pair<long long, int>, std::pair<double, double>>;

inline Positions positions(const std::filesystem::path& dir) {
  Positions out;
  const std::vector<std::string> rows = lines_of(slurp(dir / "trajectory.csv"));
  for (std::size_t i = 1; i < rows.size(); ++i) {
    double t, x, y;
    int node;
    if (std::sscanf(rows[i].c_str(), "%lf,%d,%lf,%lf", &t, &node, &x, &y) == 4) out[{std::llround(t * 1e6), node}] = {x, y};
  }
  return out;
}

/// The largest distance between the same node at the same time in two trajectory.csv files,
/// over the rows of `a` (every one of which must be in `b`: HUGE_VAL otherwise, or when `a`
/// has none), at times ≥ from_s.
inline double largest_distance(const std::filesystem::path& a_dir, const std::filesystem::path& b_dir, double from_s = 0.0) {
  const Positions a = positions(a_dir), b = positions(b_dir);
  double d = 0;
  for (const auto& [key, p] : a) {
    if (key.first < std::llround(from_s * 1e6)) continue;
    const auto it = b.find(key);
    if (it == b.end()) return HUGE_VAL;
    d = std::max(d, std::hypot(p.first - it->second.first, p.second - it->second.second));
  }
  return a.empty() ? HUGE_VAL : d;
}

}  // namespace cotrack::testing
